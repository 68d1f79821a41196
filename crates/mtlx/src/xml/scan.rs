//! A fast tokenizer for the XML that MaterialX documents use.
//!
//! MaterialX files are a small, regular subset of XML: an optional XML
//! declaration, elements with attributes in either quote, comments, and
//! whitespace (rarely text) between tags. This scanner reads exactly that
//! subset from the already validated `&str`, in one pass per tag, handing
//! out names and values as slices of the source. Anything else (a DOCTYPE,
//! CDATA, a processing instruction, a reference in text, a comment with
//! `--` inside, unusual spacing, a non-ASCII name, any malformed markup) is
//! [`Declined`]: the reader then reads the whole document again with
//! quick-xml, which stays the authority on what a document means and on
//! every error message.
//!
//! So the scanner never has to be complete, only right on what it accepts:
//! whatever it accepts, quick-xml reads the same way (the read paths test
//! compares the two on every corpus file and on generated documents).

use crate::source::Span;

/// The scanner met something it does not read; quick-xml reads the file.
#[derive(Debug)]
pub(super) struct Declined;

/// One attribute of a start tag, as positions: both read paths hand these
/// to the builder, which never needs the attribute's text as a `&str`
/// except to intern its name. Sixteen bytes: the builder copies each.
#[derive(Copy, Clone, Debug)]
pub(super) struct Attribute {
    /// The name: bytes `key_start..key_end` of the text being read.
    pub(super) key_start: u32,
    pub(super) key_end: u32,
    /// The span of the raw value in the file, which is also the value as
    /// the document holds it unless the reader decoded it (it keeps those
    /// apart, being few).
    pub(super) span: Span,
    /// Which of the commonest names it is, when the scanner knows.
    pub(super) known: KnownKey,
}

/// The attribute names that most tags carry, which the scanner recognises
/// as a whole (with the `="` after them) in one comparison of eight bytes,
/// and the builder then needs not look up.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub(super) enum KnownKey {
    /// Not recognised (it may still be one of these).
    Other,
    Name,
    Type,
    Value,
}

/// `name="`, `type="` and `value="` as the low bytes of little-endian
/// words, and masks of six and seven bytes.
const NAME_EQ: u64 = u64::from_le_bytes(*b"name=\"\0\0");
const TYPE_EQ: u64 = u64::from_le_bytes(*b"type=\"\0\0");
const VALUE_EQ: u64 = u64::from_le_bytes(*b"value=\"\0");
const SIX_BYTES: u64 = (1 << 48) - 1;
const SEVEN_BYTES: u64 = (1 << 56) - 1;

/// One piece of markup or character data.
pub(super) enum Token<'s> {
    /// Character data (no references) at `start`.
    Text { text: &'s str, start: usize },
    /// Whitespace only, holding `breaks` line feeds: at least two (a blank
    /// line), or the whitespace ends the text. Whitespace between two
    /// pieces of markup that holds no blank line gives no token.
    Blank { text: &'s str, breaks: usize, start: usize },
    /// A comment, its content and the span of the whole `<!--...-->`.
    Comment { content: &'s str, span: Span },
    /// A start tag (`empty` for `<tag/>`), spanning `span`; its attributes
    /// are in the vector passed to [`Scanner::next`]. `decode` tells whether
    /// some value holds a reference or a character to normalise.
    Start { tag: &'s str, empty: bool, span: Span, decode: bool },
    /// An end tag at `start`.
    End { tag: &'s str, start: usize },
    /// The end of the text.
    Eof,
}

/// Bytes that may start a name: ASCII letters, `_`, `:`. Names starting
/// otherwise (non-ASCII ones included) are left to quick-xml.
const NAME_START: u8 = 2;
/// XML whitespace.
const SPACE: u8 = 4;
/// Bytes of an attribute value that decoding changes: `&`, tab, line breaks.
const DECODE: u8 = 8;

const CLASS: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut b = 0;
    while b < 256 {
        let c = b as u8;
        if c.is_ascii_alphabetic() || c == b'_' || c == b':' {
            t[b] = NAME_START;
        } else if c == b' ' {
            t[b] = SPACE;
        } else if c == b'\t' || c == b'\n' || c == b'\r' {
            t[b] = SPACE | DECODE;
        } else if c == b'&' {
            t[b] = DECODE;
        }
        b += 1;
    }
    t
};

#[inline]
fn class(b: u8) -> u8 {
    CLASS[b as usize]
}

/// Eight bytes at `at`, if there are eight.
#[inline]
fn chunk(bytes: &[u8], at: usize) -> Option<u64> {
    // `at` is a position in the text, so `at + 8` cannot overflow; a slice
    // of eight bytes always converts.
    let eight = bytes.get(at..at + 8)?;
    Some(u64::from_le_bytes(eight.try_into().unwrap_or_default()))
}

const ONES: u64 = 0x0101_0101_0101_0101;
const HIGHS: u64 = 0x8080_8080_8080_8080;
const SPACES: u64 = ONES * b' ' as u64;

/// The high bit of each byte of `x` below `n` (n <= 128). Bytes above a
/// flagged one may be flagged wrongly (a borrow runs on), so only the
/// lowest flag is exact: whether any byte is below `n`, and the first one.
#[inline]
fn bytes_below(x: u64, n: u8) -> u64 {
    x.wrapping_sub(ONES * n as u64) & !x & HIGHS
}

/// Whether byte `b` ends a name: control characters, space, `! " # $ % &
/// ' ( ) * + ,`, and `/ < = >`. Every other byte, non-ASCII ones included,
/// is part of the name, as it is for quick-xml.
#[inline]
fn is_name_stop(b: u8) -> bool {
    b < b'-' || b == b'/' || (b'<'..=b'>').contains(&b)
}

/// [`is_name_stop`] on eight bytes: the lowest flagged byte is exact (each
/// term's lowest flag is, see [`bytes_below`]).
#[inline]
fn name_stops(x: u64) -> u64 {
    bytes_below(x, b'-') | bytes_below(x ^ (ONES * b'/' as u64), 1) | bytes_below(x ^ (ONES * b'<' as u64), 3)
}

/// Where the value starting at `at` ends (the index of the closing
/// `quote`), and whether it holds a byte that decoding changes (`&`, or a
/// control character such as a tab or line break: checked broadly, as
/// decoding then looks at the value itself). Eight bytes at a time, as
/// values are long enough (code, enum lists) for that to pay.
#[inline]
fn value_end(bytes: &[u8], at: usize, quote: u8) -> Option<(usize, bool)> {
    let mut j = at;
    let mut special = false;
    while let Some(x) = chunk(bytes, j) {
        let quotes = bytes_below(x ^ (ONES * quote as u64), 1);
        let decodes = bytes_below(x ^ (ONES * b'&' as u64), 1) | bytes_below(x, 0x0E);
        if quotes == 0 {
            special |= decodes != 0;
            j += 8;
            continue;
        }
        let k = quotes.trailing_zeros() / 8;
        // Flags below the first quote are exact (see bytes_below).
        special |= decodes & ((1u64 << (k * 8)) - 1) != 0;
        return Some((j + k as usize, special));
    }
    loop {
        let c = *bytes.get(j)?;
        if c == quote {
            return Some((j, special));
        }
        special |= class(c) & DECODE != 0 || c < 0x0E;
        j += 1;
    }
}

/// Reads tokens from the text of one file.
pub(super) struct Scanner<'s> {
    text: &'s str,
    bytes: &'s [u8],
    pos: usize,
    /// Offset of `text` in its file (a byte-order mark before it), added to
    /// every position handed out.
    base: usize,
}

impl<'s> Scanner<'s> {
    /// A scanner of `text`, which starts at byte `base` of its file. An XML
    /// declaration at the very start is skipped.
    pub(super) fn new(text: &'s str, base: usize) -> Result<Scanner<'s>, Declined> {
        // Every position handed out must fit the document's 31-bit text
        // references; quick-xml reads larger files.
        if base.saturating_add(text.len()) >= 1 << 31 {
            return Err(Declined);
        }
        let mut scanner = Scanner { text, bytes: text.as_bytes(), pos: 0, base };
        if text.starts_with("<?xml") && scanner.bytes.get(5).is_some_and(|&b| class(b) & SPACE != 0) {
            let end = memchr::memmem::find(&scanner.bytes[5..], b"?>").ok_or(Declined)? + 5;
            // Kept simple: a declaration holds only its pseudo-attributes.
            if scanner.bytes[5..end].iter().any(|&b| matches!(b, b'<' | b'>' | b'&')) {
                return Err(Declined);
            }
            scanner.pos = end + 2;
        }
        Ok(scanner)
    }

    /// The next token; a start tag's attributes go to `attrs` (cleared first).
    pub(super) fn next(&mut self, attrs: &mut Vec<Attribute>) -> Result<Token<'s>, Declined> {
        let bytes = self.bytes;
        let mut start = self.pos;
        if start >= bytes.len() {
            return Ok(Token::Eof);
        }
        if bytes[start] != b'<' {
            // Mostly indentation: count its line breaks on the way. Most
            // is one line break and spaces.
            let mut i = start;
            let mut breaks = 0;
            if bytes[start] == b'\n' {
                i += 1;
                breaks = 1;
            }
            loop {
                // Runs of spaces eight bytes at a time: the lowest byte of
                // `other` that is not zero is the first that is not a space.
                if let Some(x) = chunk(bytes, i) {
                    let other = x ^ SPACES;
                    if other == 0 {
                        i += 8;
                        continue;
                    }
                    i += (other.trailing_zeros() / 8) as usize;
                }
                match bytes.get(i) {
                    Some(&b) if class(b) & SPACE != 0 => {
                        breaks += usize::from(b == b'\n');
                        i += 1;
                    }
                    _ => break,
                }
            }
            if i < bytes.len() && bytes[i] == b'<' && breaks <= 1 {
                // Indentation between two pieces of markup: what the reader
                // keeps of whitespace is blank lines, and this holds none.
                start = i;
            } else if i == bytes.len() || bytes[i] == b'<' {
                self.pos = i;
                return Ok(Token::Blank { text: &self.text[start..i], breaks, start: self.base + start });
            } else {
                let end = memchr::memchr(b'<', &bytes[i..]).map_or(bytes.len(), |j| i + j);
                let text = &self.text[start..end];
                if memchr::memchr(b'&', text.as_bytes()).is_some() {
                    return Err(Declined);
                }
                self.pos = end;
                return Ok(Token::Text { text, start: self.base + start });
            }
        }
        match bytes.get(start + 1) {
            Some(b'/') => self.end_tag(start),
            Some(b'!') => self.comment(start),
            Some(&b) if class(b) & NAME_START != 0 => self.start_tag(start, attrs),
            _ => Err(Declined),
        }
    }

    /// A name starting at `at` (which must start one); returns its end: the
    /// first byte that quick-xml, too, ends a name at (whitespace, `=`), or
    /// that the scanner wants to see only outside names (`/ < >`, quotes,
    /// `&`). What lies between is the name as quick-xml reads it, so names
    /// are found eight bytes at a time and not checked byte by byte.
    #[inline]
    fn name_end(&self, at: usize) -> Result<usize, Declined> {
        let bytes = self.bytes;
        if bytes.get(at).is_none_or(|&b| class(b) & NAME_START == 0) {
            return Err(Declined);
        }
        let mut j = at + 1;
        while let Some(x) = chunk(bytes, j) {
            let stops = name_stops(x);
            if stops != 0 {
                return Ok(j + (stops.trailing_zeros() / 8) as usize);
            }
            j += 8;
        }
        Ok(j + bytes[j..].iter().position(|&b| is_name_stop(b)).unwrap_or(bytes.len() - j))
    }

    fn end_tag(&mut self, start: usize) -> Result<Token<'s>, Declined> {
        let name_end = self.name_end(start + 2)?;
        if self.bytes.get(name_end) != Some(&b'>') {
            return Err(Declined);
        }
        self.pos = name_end + 1;
        Ok(Token::End { tag: &self.text[start + 2..name_end], start: self.base + start })
    }

    fn comment(&mut self, start: usize) -> Result<Token<'s>, Declined> {
        if !self.bytes[start..].starts_with(b"<!--") {
            // A DOCTYPE or CDATA section.
            return Err(Declined);
        }
        let from = start + 4;
        // The first `-->` after the `<!--`: a `>` that two dashes precede.
        let mut p = from;
        let end = loop {
            let gt = memchr::memchr(b'>', &self.bytes[p..]).ok_or(Declined)? + p;
            if gt >= from + 2 && &self.bytes[gt - 2..gt] == b"--" {
                break gt - 2;
            }
            p = gt + 1;
        };
        let content = &self.text[from..end];
        // XML forbids `--` in a comment and a comment ending in `-`; how a
        // reader copes with them is quick-xml's to say.
        let bytes = content.as_bytes();
        let double_dash = memchr::memchr_iter(b'-', bytes).any(|q| bytes.get(q + 1) == Some(&b'-'));
        if content.ends_with('-') || double_dash {
            return Err(Declined);
        }
        self.pos = end + 3;
        Ok(Token::Comment { content, span: Span::new(self.base + start, self.base + end + 3) })
    }

    fn start_tag(&mut self, start: usize, attrs: &mut Vec<Attribute>) -> Result<Token<'s>, Declined> {
        attrs.clear();
        let bytes = self.bytes;
        let name_end = self.name_end(start + 1)?;
        let tag = &self.text[start + 1..name_end];
        let mut decode = false;
        let mut i = name_end;
        loop {
            // After the name or a value: whitespace, then another attribute
            // or the end of the tag.
            let Some(&b) = bytes.get(i) else { return Err(Declined) };
            if b == b'>' {
                return self.finish_tag(tag, start, i + 1, false, decode);
            }
            if b == b'/' {
                if bytes.get(i + 1) != Some(&b'>') {
                    return Err(Declined);
                }
                return self.finish_tag(tag, start, i + 2, true, decode);
            }
            // Mostly one space, and then a name: the byte compares come
            // first, the class table only for what they leave.
            if b != b' ' && class(b) & SPACE == 0 {
                return Err(Declined);
            }
            i += 1;
            if bytes.get(i).is_some_and(|&b| b <= b' ' && class(b) & SPACE != 0) {
                i += bytes[i..].iter().position(|&b| class(b) & SPACE == 0).unwrap_or(bytes.len() - i);
            }
            match bytes.get(i) {
                Some(b'>' | b'/') => continue,
                Some(_) => {}
                None => return Err(Declined),
            }
            let word = chunk(bytes, i).unwrap_or(0);
            let (key_end, quote, known) = if word & SIX_BYTES == NAME_EQ {
                (i + 4, b'"', KnownKey::Name)
            } else if word & SIX_BYTES == TYPE_EQ {
                (i + 4, b'"', KnownKey::Type)
            } else if word & SEVEN_BYTES == VALUE_EQ {
                (i + 5, b'"', KnownKey::Value)
            } else {
                let key_end = self.name_end(i)?;
                // `key="value"` or `key='value'`, with nothing around the `=`.
                match (bytes.get(key_end), bytes.get(key_end + 1)) {
                    (Some(b'='), Some(&q @ (b'"' | b'\''))) => (key_end, q, KnownKey::Other),
                    _ => return Err(Declined),
                }
            };
            let value_start = key_end + 2;
            let (j, special) = value_end(bytes, value_start, quote).ok_or(Declined)?;
            decode |= special;
            // Positions fit in 31 bits (`new` declines larger texts).
            let span = Span { start: (self.base + value_start) as u32, end: (self.base + j) as u32 };
            attrs.push(Attribute { key_start: i as u32, key_end: key_end as u32, span, known });
            i = j + 1;
        }
    }

    fn finish_tag(
        &mut self,
        tag: &'s str,
        start: usize,
        end: usize,
        empty: bool,
        decode: bool,
    ) -> Result<Token<'s>, Declined> {
        self.pos = end;
        let span = Span { start: (self.base + start) as u32, end: (self.base + end) as u32 };
        Ok(Token::Start { tag, empty, span, decode })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tokens(text: &str) -> Result<Vec<String>, Declined> {
        let mut scanner = Scanner::new(text, 0)?;
        let mut attrs = Vec::new();
        let mut out = Vec::new();
        loop {
            let token = scanner.next(&mut attrs)?;
            out.push(match token {
                Token::Text { text, start } => format!("text@{start}:{text:?}"),
                Token::Blank { text, breaks, start } => format!("blank@{start}/{breaks}:{text:?}"),
                Token::Comment { content, span } => format!("comment{:?}:{content}", span.range()),
                Token::Start { tag, empty, span, decode } => {
                    let attrs: Vec<String> = attrs
                        .iter()
                        .map(|a| {
                            let key = &text[a.key_start as usize..a.key_end as usize];
                            format!("{key}={}@{}", &text[a.span.range()], a.span.start)
                        })
                        .collect();
                    format!("start{:?}:{tag} {} empty={empty} decode={decode}", span.range(), attrs.join(" "))
                }
                Token::End { tag, start } => format!("end@{start}:{tag}"),
                Token::Eof => break,
            });
        }
        Ok(out)
    }

    #[test]
    fn reads_the_markup_of_materialx_documents() {
        let text = "<?xml version=\"1.0\"?>\n<materialx version='1.39'>\n  <!-- c -->\n  <image file=\"grid.<UDIM>.png\" a=\"x&amp;y\"/>\n</materialx>";
        let got = tokens(text).unwrap();
        assert_eq!(
            got,
            [
                "start22..48:materialx version=1.39@42 empty=false decode=false",
                "comment51..61: c ",
                "start64..107:image file=grid.<UDIM>.png@77 a=x&amp;y@97 empty=true decode=true",
                "end@108:materialx",
            ]
        );
    }

    #[test]
    fn values_end_at_their_quote_wherever_it_falls() {
        // Every length across the eight-byte steps, with and without a byte
        // that decoding changes, before and after the quote.
        for len in 0..20 {
            for special in [None, Some(b'&'), Some(b'\t'), Some(b'\n'), Some(b'\r')] {
                for at in 0..len.max(1) {
                    let mut value = vec![b'a'; len];
                    if let (Some(b), true) = (special, at < len) {
                        value[at] = b;
                    }
                    let mut text = value.clone();
                    text.push(b'"');
                    text.extend_from_slice(b"&\t after the quote");
                    let expect_special = special.is_some() && at < len;
                    assert_eq!(value_end(&text, 0, b'"'), Some((len, expect_special)), "{len} {special:?} {at}");
                }
            }
        }
        assert_eq!(value_end(b"abcdefghijklmnop", 0, b'"'), None);
        assert_eq!(value_end(b"ab'cd\"", 0, b'"'), Some((5, false)));
    }

    #[test]
    fn names_end_where_quick_xml_ends_them_at_every_length() {
        // Across the eight-byte steps, and names holding bytes that XML
        // allows in names (digits, `- . : _`, non-ASCII).
        for len in 1..20 {
            let name: String = "n-1.b:c_déf0123456789xyz".chars().take(len).collect();
            let text = format!("<{name} {name}=\"v\"/>\n<{name}>x</{name}>");
            let got = tokens(&text).unwrap_or_else(|_| panic!("declined {text:?}"));
            assert!(got[0].contains(&format!(":{name} {name}=v@")), "{got:?}");
            assert_eq!(
                got.last().map(String::as_str),
                Some(format!("end@{}:{name}", text.len() - name.len() - 3).as_str())
            );
        }
    }

    #[test]
    fn whitespace_between_markup_is_a_token_only_when_it_holds_a_blank_line() {
        let got = tokens("<materialx>\n  <a/>\n\n  <b/> \t <c/>\n</materialx>\n").unwrap();
        assert_eq!(
            got,
            [
                "start0..11:materialx  empty=false decode=false",
                "start14..18:a  empty=true decode=false",
                "blank@18/2:\"\\n\\n  \"",
                "start22..26:b  empty=true decode=false",
                "start29..33:c  empty=true decode=false",
                "end@34:materialx",
                "blank@46/1:\"\\n\"",
            ]
        );
    }

    #[test]
    fn declines_what_it_does_not_read() {
        for text in [
            "<!DOCTYPE x><materialx/>",
            "<materialx><![CDATA[x]]></materialx>",
            "<materialx><?pi x?></materialx>",
            "<materialx>a &amp; b</materialx>",
            "<materialx a = \"1\"/>",
            "<materialx a=\"1\"b=\"2\"/>",
            "<materialx a=1/>",
            "<materialx a=\"1/>",
            "<materialx></materialx >",
            "<materialx><!-- a -- b --></materialx>",
            "<materialx><!-- a ---></materialx>",
            "<ématerialx/>",
            "<materialx a\"b=\"1\"/>",
            "<materialx a/b=\"1\"/>",
            "<materialx a<b=\"1\"/>",
            "<materialx a&amp;b=\"1\"/>",
            "<materialx/ >",
            "<materialx",
            "< materialx/>",
        ] {
            assert!(tokens(text).is_err(), "{text}");
        }
    }
}
