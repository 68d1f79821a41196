//! Character data as MaterialX's XML layer (pugixml) reads and writes it.
//!
//! Reading an attribute value: line breaks are normalised (`\r\n` and `\r`
//! to `\n`), then every literal tab, line feed and carriage return becomes a
//! space (XML attribute-value normalisation, which pugixml applies), and only
//! then are references expanded, so `&#10;` survives as a line feed. The five
//! predefined entities and numeric character references are expanded; any
//! other reference is an error (no DTD entity is ever expanded).
//!
//! Writing an attribute value: `&` and `"` are escaped, and every control
//! character but tab becomes a two-digit reference (`&#10;`), exactly as
//! pugixml writes them; `<`, `>` and `'` are written as they are.

use std::borrow::Cow;

/// A reference that could not be expanded, at byte `offset` of the raw text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadReference {
    /// Byte offset of the `&` in the raw text.
    pub offset: usize,
    /// What is wrong.
    pub message: String,
}

/// Decodes a raw attribute value (the bytes between the quotes).
pub fn decode_attribute(raw: &str) -> Result<Cow<'_, str>, BadReference> {
    decode(raw, true)
}

/// Decodes raw character data between tags (whitespace is kept).
pub fn decode_text(raw: &str) -> Result<Cow<'_, str>, BadReference> {
    decode(raw, false)
}

fn decode(raw: &str, normalise_whitespace: bool) -> Result<Cow<'_, str>, BadReference> {
    let needs_work = |b: u8| b == b'&' || b == b'\r' || (normalise_whitespace && (b == b'\n' || b == b'\t'));
    if !raw.bytes().any(needs_work) {
        return Ok(Cow::Borrowed(raw));
    }
    let bytes = raw.as_bytes();
    let mut out = String::with_capacity(raw.len());
    let mut i = 0;
    let mut plain_start = 0;
    while i < bytes.len() {
        let b = bytes[i];
        if !needs_work(b) {
            i += 1;
            continue;
        }
        out.push_str(&raw[plain_start..i]);
        match b {
            b'\r' => {
                // \r\n and a lone \r are one line break.
                if bytes.get(i + 1) == Some(&b'\n') {
                    i += 1;
                }
                out.push(if normalise_whitespace { ' ' } else { '\n' });
                i += 1;
            }
            b'\n' | b'\t' => {
                out.push(' ');
                i += 1;
            }
            _ => {
                let end = raw[i..].find(';').map(|e| i + e).ok_or_else(|| BadReference {
                    offset: i,
                    message: "'&' not followed by a reference ending in ';' (write '&amp;' for a literal '&')".into(),
                })?;
                let name = &raw[i + 1..end];
                out.push(expand_reference(name).ok_or_else(|| BadReference {
                    offset: i,
                    message: format!("unknown or invalid reference '&{name};'"),
                })?);
                i = end + 1;
            }
        }
        plain_start = i;
    }
    out.push_str(&raw[plain_start..]);
    Ok(Cow::Owned(out))
}

fn expand_reference(name: &str) -> Option<char> {
    match name {
        "lt" => Some('<'),
        "gt" => Some('>'),
        "amp" => Some('&'),
        "quot" => Some('"'),
        "apos" => Some('\''),
        _ => {
            let code = if let Some(hex) = name.strip_prefix("#x").or_else(|| name.strip_prefix("#X")) {
                u32::from_str_radix(hex, 16).ok()?
            } else {
                name.strip_prefix('#')?.parse::<u32>().ok()?
            };
            // XML forbids NUL in documents.
            if code == 0 {
                return None;
            }
            char::from_u32(code)
        }
    }
}

/// Appends `value` to `out` escaped for a double-quoted attribute, as pugixml does.
pub fn escape_attribute_into(out: &mut String, value: &str) {
    // Nearly every value needs no escape.
    if !needs_attribute_escape(value.as_bytes()) {
        out.push_str(value);
        return;
    }
    for ch in value.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            c if (c as u32) < 32 && c != '\t' => {
                let n = c as u32;
                out.push_str("&#");
                out.push(char::from(b'0' + (n / 10) as u8));
                out.push(char::from(b'0' + (n % 10) as u8));
                out.push(';');
            }
            c => out.push(c),
        }
    }
}

/// Whether an attribute byte is escaped: `&`, `"`, and control characters
/// but the tab.
const ATTRIBUTE_SPECIAL: [bool; 256] = {
    let mut table = [false; 256];
    let mut b = 0;
    while b < 32 {
        table[b] = b != b'\t' as usize;
        b += 1;
    }
    table[b'&' as usize] = true;
    table[b'"' as usize] = true;
    table
};

/// Whether `value` holds a byte that [`escape_attribute_into`] escapes.
/// Eight bytes at a time, as one word tested for a control byte, a `&` or a
/// `"` (a word that may hold one is looked at byte by byte), and the tail
/// through a table: values are short (names, types, a few numbers), so a
/// vectorised check spent most of its time on its own set-up and tail.
#[inline]
fn needs_attribute_escape(value: &[u8]) -> bool {
    const ONES: u64 = u64::from_ne_bytes([0x01; 8]);
    const HIGHS: u64 = u64::from_ne_bytes([0x80; 8]);
    // Whether some byte of `x` is zero (exact as to whether, not which).
    let has_zero = |x: u64| x.wrapping_sub(ONES) & !x & HIGHS != 0;
    let special = |b: &u8| ATTRIBUTE_SPECIAL[usize::from(*b)];
    let mut words = value.chunks_exact(8);
    for word in &mut words {
        let Ok(bytes) = <[u8; 8]>::try_from(word) else { continue };
        let x = u64::from_ne_bytes(bytes);
        // A byte below 32 (the word less 32 in every byte borrows into
        // a high bit that the byte itself did not have).
        let control = x.wrapping_sub(ONES * 32) & !x & HIGHS != 0;
        let quote_or_amp = has_zero(x ^ (ONES * u64::from(b'"'))) || has_zero(x ^ (ONES * u64::from(b'&')));
        if (control || quote_or_amp) && word.iter().any(special) {
            return true;
        }
    }
    words.remainder().iter().any(special)
}

/// Appends `text` to `out` escaped as character data.
pub fn escape_text_into(out: &mut String, text: &str) {
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c => out.push(c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_escape_check_finds_every_special_byte_at_every_place() {
        for len in 0..20 {
            assert!(!needs_attribute_escape(&vec![b'a'; len]));
            assert!(!needs_attribute_escape(&vec![b'\t'; len]));
            for at in 0..len {
                for special in [b'&', b'"', 0, 1, b'\n', b'\r', 31] {
                    let mut value = vec![b'x'; len];
                    value[at] = special;
                    assert!(needs_attribute_escape(&value), "{special} at {at} of {len}");
                }
                // Bytes just above the special ones, and high bytes.
                for plain in [b' ', b'!', b'#', b'%', b'\'', 0x7f, 0x80, 0xa2, 0xff] {
                    let mut value = vec![b'x'; len];
                    value[at] = plain;
                    assert!(!needs_attribute_escape(&value), "{plain} at {at} of {len}");
                }
            }
        }
    }

    #[test]
    fn attribute_whitespace_is_normalised_before_references() {
        assert_eq!(decode_attribute("a\tb\nc\r\nd").unwrap(), "a b c d");
        assert_eq!(decode_attribute("a&#10;b&#9;c").unwrap(), "a\nb\tc");
        assert_eq!(decode_attribute("1 &amp; &lt;2&gt; &quot;&apos;").unwrap(), "1 & <2> \"'");
        assert_eq!(decode_attribute("&#x41;&#66;").unwrap(), "AB");
        assert!(matches!(decode_attribute("grid.<UDIM>.png").unwrap(), Cow::Borrowed(_)));
    }

    #[test]
    fn bad_references_are_errors_with_offsets() {
        let err = decode_attribute("ab &foo; c").unwrap_err();
        assert_eq!(err.offset, 3);
        assert!(decode_attribute("a & b").is_err());
        assert!(decode_attribute("&#0;").is_err());
        assert!(decode_attribute("&#xD800;").is_err());
    }

    #[test]
    fn text_keeps_whitespace() {
        assert_eq!(decode_text("a\tb\r\nc").unwrap(), "a\tb\nc");
    }

    #[test]
    fn attribute_escaping_matches_pugixml() {
        let mut out = String::new();
        escape_attribute_into(&mut out, "1 & <2> \"' \t\n\r\u{1}\u{7f}");
        assert_eq!(out, "1 &amp; <2> &quot;' \t&#10;&#13;&#01;\u{7f}");
    }
}
