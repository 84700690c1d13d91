//! What every report page inlines: three.js (vendored under `crates/sim/vendor/three/`), the
//! page's own script and style, and the base64 encoding that turns them into `data:` URLs.
//!
//! three.js ships ES modules only, and a module cannot be pasted into a page and imported by
//! name: the page's import map names each module by a `data:text/javascript;base64,…` URL,
//! so `import * as THREE from 'three'` (in `report.js` and in the add-ons) resolves without
//! any network or file. base64 costs a third more bytes than the source (the minified core is
//! 0.69 MB, 0.92 MB inlined), the price of a page that opens offline from one file.

/// The vendored three.js version.
pub const THREE_VERSION: &str = "0.170.0";

const THREE: &str = include_str!("../../vendor/three/three.module.min.js");
const ORBIT_CONTROLS: &str = include_str!("../../vendor/three/OrbitControls.js");
const STL_LOADER: &str = include_str!("../../vendor/three/STLLoader.js");
const OBJ_LOADER: &str = include_str!("../../vendor/three/OBJLoader.js");
/// three.js's MIT licence, repeated in every page that inlines it.
const THREE_LICENSE: &str = include_str!("../../vendor/three/LICENSE");
/// The replay: scene, robots, controls, the time cursor on the plots.
pub(super) const REPORT_JS: &str = include_str!("report.js");
/// The page's style.
pub(super) const REPORT_CSS: &str = include_str!("report.css");

/// The `<script type="importmap">` element that names the inlined three.js modules.
pub(super) fn import_map() -> String {
    let url = |source: &str| format!("data:text/javascript;base64,{}", base64(source.as_bytes()));
    let map = serde_json::json!({
        "imports": {
            "three": url(THREE),
            "three/addons/OrbitControls.js": url(ORBIT_CONTROLS),
            "three/addons/STLLoader.js": url(STL_LOADER),
            "three/addons/OBJLoader.js": url(OBJ_LOADER),
        }
    });
    // the licence holds no "--", so it cannot end the comment early
    let license = THREE_LICENSE.replace("--", "- -");
    format!(
        "<!-- three.js {THREE_VERSION}, inlined below as base64 data: URLs.\n{license}-->\n\
         <script type=\"importmap\">{map}</script>\n"
    )
}

/// Standard base64 (RFC 4648, with padding) of `bytes`.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(char::from(ALPHABET[(n >> (18 - 6 * k) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded);
        }
    }
}
