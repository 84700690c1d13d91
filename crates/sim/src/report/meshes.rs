//! Mesh files of a robot's visuals: where `<mesh filename>` points and what the page can draw.
//!
//! A file name resolves as ROS tools resolve it: `package://NAME/rest` in the directory of
//! package NAME (a `--package-path NAME=DIR` given by the user first, then `ROS_PACKAGE_PATH`:
//! each of its directories that is NAME or holds NAME), `file:///abs` as that path, anything
//! else relative to the URDF's directory. STL (binary or ASCII) and OBJ files are inlined and
//! drawn by three.js's loaders; any other format (DAE, glTF, …) and any file that cannot be
//! read is left out with a warning naming it, and its body falls back to capsules.

use std::path::{Path, PathBuf};

/// Where each ROS package lives, for `package://` file names.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PackagePaths {
    /// (package name, its directory), searched in order before `ROS_PACKAGE_PATH`.
    pub given: Vec<(String, PathBuf)>,
    /// The directories of `ROS_PACKAGE_PATH` (each a package directory or a parent of some).
    pub ros_package_path: Vec<PathBuf>,
}

impl PackagePaths {
    /// The packages `given` (`NAME=DIR` already split) and the `ROS_PACKAGE_PATH` of the
    /// environment, if set.
    pub fn new(given: Vec<(String, PathBuf)>) -> Self {
        let ros_package_path = std::env::var_os("ROS_PACKAGE_PATH")
            .map(|v| std::env::split_paths(&v).collect())
            .unwrap_or_default();
        PackagePaths {
            given,
            ros_package_path,
        }
    }

    /// Splits `NAME=DIR` (the `--package-path` argument); `Err` says what is wrong with it.
    pub fn parse_entry(entry: &str) -> Result<(String, PathBuf), String> {
        match entry.split_once('=') {
            Some((name, dir)) if !name.is_empty() && !dir.is_empty() && !name.contains('/') => {
                Ok((name.to_owned(), PathBuf::from(dir)))
            }
            _ => Err(format!(
                "expected NAME=DIR (a ROS package name, '=', its directory), found '{entry}'"
            )),
        }
    }

    /// The directory of package `name`, if one is known.
    fn package(&self, name: &str) -> Option<PathBuf> {
        if let Some((_, dir)) = self.given.iter().find(|(n, _)| n == name) {
            return Some(dir.clone());
        }
        self.ros_package_path.iter().find_map(|dir| {
            if dir.file_name().is_some_and(|f| f == name) {
                Some(dir.clone())
            } else {
                let inside = dir.join(name);
                inside.is_dir().then_some(inside)
            }
        })
    }

    /// The file a `<mesh filename>` names, relative names against `urdf_dir`; `Err` says why
    /// it cannot be found.
    pub fn resolve(&self, filename: &str, urdf_dir: &Path) -> Result<PathBuf, String> {
        if let Some(rest) = filename.strip_prefix("package://") {
            let (name, path) = rest.split_once('/').unwrap_or((rest, ""));
            let dir = self.package(name).ok_or_else(|| {
                format!(
                    "package '{name}' is unknown (give --package-path {name}=DIR, or set \
                     ROS_PACKAGE_PATH)"
                )
            })?;
            return Ok(dir.join(path));
        }
        if let Some(path) = filename.strip_prefix("file://") {
            return Ok(PathBuf::from(path));
        }
        Ok(urdf_dir.join(filename))
    }
}

/// A mesh format the page draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshFormat {
    /// STL, binary or ASCII (three.js's `STLLoader` tells them apart).
    Stl,
    /// Wavefront OBJ (geometry only: materials come from the URDF).
    Obj,
}

/// The format of `path` by its extension, or why the page cannot draw it.
pub fn mesh_format(path: &Path) -> Result<MeshFormat, String> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("stl") => Ok(MeshFormat::Stl),
        Some("obj") => Ok(MeshFormat::Obj),
        Some(other) => Err(format!("the report draws STL and OBJ meshes, not .{other}")),
        None => Err("a mesh file without an extension (STL or OBJ expected)".to_owned()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_by_package_file_url_and_relative_path() {
        let tmp = std::env::temp_dir().join(format!("rbd-packages-{}", std::process::id()));
        std::fs::create_dir_all(tmp.join("ros/my_robot")).unwrap();
        let paths = PackagePaths {
            given: vec![("given_pkg".to_owned(), PathBuf::from("/opt/given"))],
            ros_package_path: vec![tmp.join("ros"), PathBuf::from("/elsewhere/direct_pkg")],
        };
        let urdf_dir = Path::new("/robots");
        let resolve = |name| paths.resolve(name, urdf_dir);
        assert_eq!(
            resolve("package://given_pkg/meshes/a.stl"),
            Ok(PathBuf::from("/opt/given/meshes/a.stl"))
        );
        assert_eq!(
            resolve("package://my_robot/m/b.obj"),
            Ok(tmp.join("ros/my_robot/m/b.obj"))
        );
        assert_eq!(
            resolve("package://direct_pkg/c.stl"),
            Ok(PathBuf::from("/elsewhere/direct_pkg/c.stl"))
        );
        assert_eq!(resolve("file:///x/y.stl"), Ok(PathBuf::from("/x/y.stl")));
        assert_eq!(
            resolve("meshes/link_0.obj"),
            Ok(PathBuf::from("/robots/meshes/link_0.obj"))
        );
        let unknown = resolve("package://nowhere/a.stl").unwrap_err();
        assert!(unknown.contains("'nowhere'") && unknown.contains("--package-path"));
        std::fs::remove_dir_all(&tmp).unwrap();
    }

    #[test]
    fn package_entries_parse_or_say_what_is_wrong() {
        assert_eq!(
            PackagePaths::parse_entry("pkg=/a/b"),
            Ok(("pkg".to_owned(), PathBuf::from("/a/b")))
        );
        for bad in ["pkg", "=dir", "pkg=", "a/b=dir"] {
            assert!(
                PackagePaths::parse_entry(bad)
                    .unwrap_err()
                    .contains("NAME=DIR")
            );
        }
    }

    #[test]
    fn formats_by_extension() {
        assert_eq!(mesh_format(Path::new("a/b.STL")), Ok(MeshFormat::Stl));
        assert_eq!(mesh_format(Path::new("b.obj")), Ok(MeshFormat::Obj));
        assert!(
            mesh_format(Path::new("c.dae"))
                .unwrap_err()
                .contains(".dae")
        );
    }
}
