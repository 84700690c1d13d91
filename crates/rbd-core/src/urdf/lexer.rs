//! A tokenizer that splits URDF text exactly where RustyXML 0.3 (the XML parser under
//! `urdf-rs`) does, and the XML entity replacement it applies to attribute values.

use std::borrow::Cow;

use crate::error::UrdfErrorKind;

/// `prefix:name` → `name`, as RustyXML splits a qualified name.
pub(super) fn local_name(name: &str) -> &str {
    match colon(name) {
        Some(i) => name.get(i + 1..).unwrap_or_default(),
        None => name,
    }
}

/// Index of the first `:` (a byte loop: names are short, and this runs for every name).
fn colon(name: &str) -> Option<usize> {
    name.as_bytes().iter().position(|&b| b == b':')
}

/// `prefix:name` → `Some("prefix")`; `None` for an unqualified name.
pub(super) fn prefix(name: &str) -> Option<&str> {
    colon(name).and_then(|i| name.get(..i))
}

/// XML entities replaced as RustyXML replaces them; `None` for an invalid entity, or for a
/// character reference to a character that XML does not allow (`&#0;`: RustyXML takes it, the
/// XML parser that `urdf-rs` runs next refuses it).
pub(super) fn unescape(raw: &str) -> Option<Cow<'_, str>> {
    if !raw.as_bytes().contains(&b'&') {
        return Some(Cow::Borrowed(raw));
    }
    let mut parts = raw.split('&');
    let mut out = parts.next().unwrap_or_default().to_owned();
    for part in parts {
        let (entity, rest) = part.split_once(';')?;
        let c = match entity {
            "quot" => '"',
            "apos" => '\'',
            "gt" => '>',
            "lt" => '<',
            "amp" => '&',
            _ => {
                let code = if let Some(hex) = entity.strip_prefix("#x") {
                    u32::from_str_radix(hex, 16).ok()
                } else if let Some(dec) = entity.strip_prefix('#') {
                    dec.parse().ok()
                } else {
                    None
                };
                char::from_u32(code?).filter(|&c| is_xml_char(c))?
            }
        };
        out.push(c);
        out.push_str(rest);
    }
    Some(Cow::Owned(out))
}

/// A name as XML 1.0 defines one (its `Name` production). RustyXML takes anything up to the
/// next delimiter as a name (`"effort` in `<limit "effort="1">`); the XML parser that `urdf-rs`
/// runs after it refuses what is not a name.
pub(super) fn is_xml_name(name: &str) -> bool {
    let start = |c: char| {
        matches!(c, ':' | 'A'..='Z' | '_' | 'a'..='z' | '\u{c0}'..='\u{d6}' | '\u{d8}'..='\u{f6}'
            | '\u{f8}'..='\u{2ff}' | '\u{370}'..='\u{37d}' | '\u{37f}'..='\u{1fff}'
            | '\u{200c}'..='\u{200d}' | '\u{2070}'..='\u{218f}' | '\u{2c00}'..='\u{2fef}'
            | '\u{3001}'..='\u{d7ff}' | '\u{f900}'..='\u{fdcf}' | '\u{fdf0}'..='\u{fffd}'
            | '\u{10000}'..='\u{effff}')
    };
    // the usual case, ASCII: letters, `_` and `:` to start, digits, `-` and `.` after
    if name.is_ascii() {
        let bytes = name.as_bytes();
        return bytes
            .first()
            .is_some_and(|&b| b.is_ascii_alphabetic() || b == b'_' || b == b':')
            && bytes
                .iter()
                .all(|&b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b':' | b'-' | b'.'));
    }
    let mut chars = name.chars();
    chars.next().is_some_and(start)
        && chars.all(|c| {
            start(c)
                || matches!(c, '-' | '.' | '0'..='9' | '\u{b7}' | '\u{300}'..='\u{36f}'
                    | '\u{203f}'..='\u{2040}')
        })
}

/// The first character of `text` that XML 1.0 does not allow, and its byte offset: a control
/// character other than tab, line feed and carriage return, or U+FFFE, U+FFFF (the text is
/// UTF-8, so it holds no surrogates).
pub(super) fn first_non_xml_char(text: &str) -> Option<(usize, char)> {
    let bytes = text.as_bytes();
    let at = bytes.iter().enumerate().position(|(i, &b)| {
        (b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r'))
            || (b == 0xef
                && bytes.get(i + 1) == Some(&0xbf)
                && matches!(bytes.get(i + 2), Some(0xbe | 0xbf)))
    })?;
    text.get(at..)?.chars().next().map(|c| (at, c))
}

/// A character XML 1.0 allows in a document (its `Char` production).
fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{d7ff}' | '\u{e000}'..='\u{fffd}' | '\u{10000}'..)
}

/// `what` at the line and column of byte `at`.
pub(super) fn syntax_error(text: &str, at: usize, what: &str) -> UrdfErrorKind {
    let before = text.as_bytes().get(..at).unwrap_or(text.as_bytes());
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let column = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
    UrdfErrorKind::Parse(format!("{what} at line {line}, column {column}"))
}

/// One piece of markup, delimited as RustyXML 0.3 delimits it.
pub(super) enum Token<'a> {
    /// `<name attr="value" …>`, or `<name …/>` when `empty`; names qualified, values raw.
    Start {
        name: &'a str,
        attributes: Vec<(&'a str, &'a str)>,
        empty: bool,
    },
    /// `</name>`.
    End { name: &'a str },
    /// Character data between tags (entities not replaced).
    Text(&'a str),
    /// The content of a CDATA section (`<![CDATA[…]]>`): text, without entities.
    CData(&'a str),
    /// A comment, processing instruction or doctype.
    Other,
}

/// Splits a document into [`Token`]s exactly where RustyXML 0.3's state machine does, including
/// its quirks, so that the nesting counted here is the nesting RustyXML builds: a processing
/// instruction ends at the first `>` after any `?`; a tag name runs to `/`, `>` or white space
/// and may hold quotes; an attribute name runs to `=` and may hold `>`. Where RustyXML reports
/// a syntax error (and stops), the lexer returns `Err(byte offset)`.
pub(super) struct Lexer<'a> {
    pub(super) text: &'a str,
    pub(super) pos: usize,
}

/// White space as RustyXML knows it.
fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n')
}

impl<'a> Lexer<'a> {
    pub(super) fn next_token(&mut self) -> Option<Result<Token<'a>, usize>> {
        let bytes = self.text.as_bytes();
        let start = self.pos;
        if start >= bytes.len() {
            return None;
        }
        if bytes[start] != b'<' {
            let end = self.find(start, b"<").unwrap_or(bytes.len());
            self.pos = end;
            return Some(Ok(Token::Text(self.slice(start, end))));
        }
        match self.markup(start) {
            Ok((token, end)) => {
                self.pos = end;
                Some(Ok(token))
            }
            Err(at) => {
                self.pos = bytes.len();
                Some(Err(at))
            }
        }
    }

    /// First index `>= from` where `pattern` starts.
    fn find(&self, from: usize, pattern: &[u8]) -> Option<usize> {
        let bytes = self.text.as_bytes();
        let (&first, tail) = pattern.split_first()?;
        let mut at = from;
        loop {
            // scan for the first byte, then compare the rest: no call per byte
            at += bytes.get(at..)?.iter().position(|&b| b == first)?;
            if bytes.get(at + 1..at + pattern.len()) == Some(tail) {
                return Some(at);
            }
            at += 1;
        }
    }

    /// First index `>= from` whose byte satisfies `pred`.
    fn find_byte(&self, from: usize, pred: impl Fn(u8) -> bool) -> Option<usize> {
        let rest = self.text.as_bytes().get(from..)?;
        rest.iter().position(|&b| pred(b)).map(|p| from + p)
    }

    fn slice(&self, from: usize, to: usize) -> &'a str {
        self.text.get(from..to).unwrap_or_default()
    }

    fn byte(&self, i: usize) -> Option<u8> {
        self.text.as_bytes().get(i).copied()
    }

    /// The markup starting with the `<` at `lt`, and the index just after it.
    fn markup(&self, lt: usize) -> Result<(Token<'a>, usize), usize> {
        let eof = self.text.len();
        match self.byte(lt + 1) {
            None => Err(eof),
            // processing instruction: ends at the first `>` after a `?`
            Some(b'?') => {
                let question = self.find(lt + 2, b"?").ok_or(eof)?;
                let end = self.find(question + 1, b">").ok_or(eof)?;
                Ok((Token::Other, end + 1))
            }
            Some(b'!') => match self.byte(lt + 2) {
                // comment: ends at the first `--`, which must be followed by `>`
                Some(b'-') if self.byte(lt + 3) == Some(b'-') => {
                    let dashes = self.find(lt + 4, b"--").ok_or(eof)?;
                    match self.byte(dashes + 2) {
                        Some(b'>') => Ok((Token::Other, dashes + 3)),
                        _ => Err(dashes + 2),
                    }
                }
                Some(b'[') if self.text.as_bytes().get(lt + 3..lt + 9) == Some(b"CDATA[") => {
                    let end = self.find(lt + 9, b"]]>").ok_or(eof)?;
                    Ok((Token::CData(self.slice(lt + 9, end)), end + 3))
                }
                Some(b'D')
                    if self.text.as_bytes().get(lt + 3..lt + 9) == Some(b"OCTYPE")
                        && self.byte(lt + 9).is_some_and(is_space) =>
                {
                    let end = self.find(lt + 10, b">").ok_or(eof)?;
                    Ok((Token::Other, end + 1))
                }
                _ => Err(lt + 2),
            },
            // end tag: the name runs to white space or `>`
            Some(b'/') => {
                let name_end = self
                    .find_byte(lt + 2, |b| is_space(b) || b == b'>')
                    .ok_or(eof)?;
                let name = self.slice(lt + 2, name_end);
                let close = self.find_byte(name_end, |b| !is_space(b)).ok_or(eof)?;
                match self.byte(close) {
                    Some(b'>') => Ok((Token::End { name }, close + 1)),
                    _ => Err(close),
                }
            }
            // start tag: the first character always belongs to the name
            Some(_) => {
                let name_end = self
                    .find_byte(lt + 2, |b| is_space(b) || b == b'/' || b == b'>')
                    .ok_or(eof)?;
                let name = self.slice(lt + 1, name_end);
                let mut attributes = Vec::new();
                let mut i = name_end;
                loop {
                    i = self.find_byte(i, |b| !is_space(b)).ok_or(eof)?;
                    match self.byte(i) {
                        Some(b'>') => {
                            let token = Token::Start {
                                name,
                                attributes,
                                empty: false,
                            };
                            return Ok((token, i + 1));
                        }
                        Some(b'/') if self.byte(i + 1) == Some(b'>') => {
                            let token = Token::Start {
                                name,
                                attributes,
                                empty: true,
                            };
                            return Ok((token, i + 2));
                        }
                        Some(b'/') => return Err(i + 1),
                        _ => {}
                    }
                    // attribute name: its first character (even `=`), then up to `=`; after white
                    // space only `=` may follow
                    let name_start = i;
                    let mut name_stop = None;
                    i += 1;
                    loop {
                        match self.byte(i) {
                            None => return Err(eof),
                            Some(b'=') => break,
                            Some(b) if is_space(b) => {
                                name_stop.get_or_insert(i);
                            }
                            Some(_) if name_stop.is_some() => return Err(i),
                            Some(_) => {}
                        }
                        i += 1;
                    }
                    let attr = self.slice(name_start, name_stop.unwrap_or(i));
                    let quote_at = self.find_byte(i + 1, |b| !is_space(b)).ok_or(eof)?;
                    let quote = match self.byte(quote_at) {
                        Some(q @ (b'"' | b'\'')) => q,
                        _ => return Err(quote_at),
                    };
                    let value_end = self.find(quote_at + 1, &[quote]).ok_or(eof)?;
                    attributes.push((attr, self.slice(quote_at + 1, value_end)));
                    i = value_end + 1;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn characters_xml_forbids_are_found_and_the_rest_pass() {
        assert_eq!(first_non_xml_char("a\tb\r\nc \u{feff}é\u{fffd}𝄞"), None);
        assert_eq!(first_non_xml_char("ab\0c"), Some((2, '\0')));
        assert_eq!(first_non_xml_char("é\u{1b}"), Some((2, '\u{1b}')));
        assert_eq!(first_non_xml_char("x\u{fffe}"), Some((1, '\u{fffe}')));
        assert_eq!(first_non_xml_char("\u{ffff}"), Some((0, '\u{ffff}')));
        assert_eq!(unescape("&#0;"), None);
        assert_eq!(unescape("&#xFFFE;"), None);
        assert_eq!(unescape("a&#10;&amp;b").as_deref(), Some("a\n&b"));
    }

    #[test]
    fn xml_names() {
        for name in ["robot", "xacro:link", "_a-b.c9", "é", "ｌｉｎｋ", "a·b"] {
            assert!(is_xml_name(name), "{name}");
        }
        for name in [
            "", "\"effort", "q\"", "9a", "-a", ".a", "a b", "a<", "a>b", "·a",
        ] {
            assert!(!is_xml_name(name), "{name}");
        }
    }

    #[test]
    fn find_matches_windows_search() {
        let lexer = Lexer {
            text: "a?b?>c--d-->]]x]]>",
            pos: 0,
        };
        for pattern in [&b"?"[..], b"?>", b"--", b"]]>", b"zz"] {
            for from in 0..=lexer.text.len() + 1 {
                let expected = lexer
                    .text
                    .as_bytes()
                    .get(from..)
                    .and_then(|rest| rest.windows(pattern.len()).position(|w| w == pattern))
                    .map(|p| from + p);
                assert_eq!(
                    lexer.find(from, pattern),
                    expected,
                    "{pattern:?} from {from}"
                );
            }
        }
    }
}
