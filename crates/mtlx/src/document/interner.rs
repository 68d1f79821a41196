//! Interned strings for the small vocabularies of a document: categories and
//! attribute names. Element names and values are not interned (they are
//! mostly unique); they stay in the source text, or the document's text buffer.
//!
//! The commonest attribute names and categories are interned up front, in
//! a fixed order, so their symbols are the same in every document and are
//! found by a `match` on the string (compiled to a few integer
//! comparisons) instead of a hash look-up: reading interns every attribute
//! name, and every attribute query needs the symbol of the name asked for.

use rustc_hash::FxBuildHasher;
use std::hash::BuildHasher;

/// An interned string: an index into an [`Interner`].
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub(crate) struct Sym(pub(crate) u32);

impl Sym {
    /// The symbol of `type` in every interner.
    pub(crate) const TYPE: Sym = Sym(1);
    /// The symbol of `value` in every interner.
    pub(crate) const VALUE: Sym = Sym(2);
    /// The symbols of the binding attributes in every interner.
    pub(crate) const NODENAME: Sym = Sym(3);
    pub(crate) const NODEGRAPH: Sym = Sym(4);
    pub(crate) const OUTPUT: Sym = Sym(5);
    pub(crate) const INTERFACENAME: Sym = Sym(6);
    /// The symbols of `nodedef` and `namespace` in every interner (what
    /// decides where a node's definition is looked for).
    pub(crate) const NODEDEF: Sym = Sym(9);
    /// The symbols of the attributes that qualify a value, in every interner.
    pub(crate) const COLORSPACE: Sym = Sym(11);
    pub(crate) const UNIT: Sym = Sym(15);
    pub(crate) const UNITTYPE: Sym = Sym(16);
    pub(crate) const NAMESPACE: Sym = Sym(27);
}

/// The strings every interner starts with, their symbols their positions.
const WELL_KNOWN: [&str; 66] = [
    "materialx",
    "type",
    "value",
    "nodename",
    "nodegraph",
    "output",
    "interfacename",
    "uniform",
    "input",
    "nodedef",
    "version",
    "colorspace",
    "node",
    "channels",
    "defaultgeomprop",
    "unit",
    "unittype",
    "xpos",
    "ypos",
    "doc",
    "comment",
    "newline",
    "implementation",
    "member",
    "target",
    "isdefaultversion",
    "inherit",
    "namespace",
    "nodegroup",
    "default",
    "enum",
    "enumvalues",
    "uiname",
    "sourcecode",
    "defaultinput",
    "uimin",
    "uimax",
    "uifolder",
    "function",
    "file",
    "uisoftmin",
    "uisoftmax",
    "uiadvanced",
    "implname",
    "material",
    "geom",
    "uivisible",
    "typedef",
    "text",
    "xi:include",
    "href",
    "fileprefix",
    "geomprop",
    "multiply",
    "surfacematerial",
    "image",
    "convert",
    "constant",
    "mix",
    "add",
    "subtract",
    "ifgreater",
    "divide",
    "extract",
    "surface",
    "standard_surface",
];

/// The symbol of a [`WELL_KNOWN`] string. Length, first and last byte
/// single out one candidate (rarely two), so one comparison settles it.
#[inline]
fn well_known(b: &[u8]) -> Option<Sym> {
    let (&first, &last) = (b.first()?, b.last()?);
    let index = match (b.len(), first, last) {
        (3, b'a', b'd') => 59,
        (3, b'd', b'c') => 19,
        (3, b'm', b'x') => 58,
        (4, b'e', b'm') => 30,
        (4, b'f', b'e') => 39,
        (4, b'g', b'm') => 45,
        (4, b'h', b'f') => 50,
        (4, b'n', b'e') => 12,
        (4, b't', b'e') => 1,
        (4, b't', b't') => 48,
        (4, b'u', b't') => 15,
        (4, b'x', b's') => 17,
        (4, b'y', b's') => 18,
        (5, b'i', b'e') => 55,
        (5, b'i', b't') => 8,
        (5, b'u', b'n') => 35,
        (5, b'u', b'x') => 36,
        (5, b'v', b'e') => 2,
        (6, b'd', b'e') => 62,
        (6, b'm', b'r') => 23,
        (6, b'o', b't') => 5,
        (6, b't', b't') => 24,
        (6, b'u', b'e') => 32,
        (7, b'c', b't') => {
            if b == WELL_KNOWN[20].as_bytes() {
                20
            } else if b == WELL_KNOWN[56].as_bytes() {
                56
            } else {
                return None;
            }
        }
        (7, b'd', b't') => 29,
        (7, b'e', b't') => 63,
        (7, b'i', b't') => 26,
        (7, b'n', b'e') => 21,
        (7, b'n', b'f') => 9,
        (7, b's', b'e') => 64,
        (7, b't', b'f') => 47,
        (7, b'u', b'm') => 7,
        (7, b'v', b'n') => 10,
        (8, b'c', b's') => 13,
        (8, b'c', b't') => 57,
        (8, b'f', b'n') => 38,
        (8, b'g', b'p') => 52,
        (8, b'i', b'e') => 43,
        (8, b'm', b'l') => 44,
        (8, b'm', b'y') => 53,
        (8, b'n', b'e') => 3,
        (8, b's', b't') => 60,
        (8, b'u', b'e') => 16,
        (8, b'u', b'r') => 37,
        (9, b'i', b'r') => 61,
        (9, b'm', b'x') => 0,
        (9, b'n', b'e') => 27,
        (9, b'n', b'h') => 4,
        (9, b'n', b'p') => 28,
        (9, b'u', b'e') => 46,
        (9, b'u', b'n') => 40,
        (9, b'u', b'x') => 41,
        (10, b'c', b'e') => 11,
        (10, b'e', b's') => 31,
        (10, b'f', b'x') => 51,
        (10, b's', b'e') => 33,
        (10, b'u', b'd') => 42,
        (10, b'x', b'e') => 49,
        (12, b'd', b't') => 34,
        (13, b'i', b'e') => 6,
        (14, b'i', b'n') => 22,
        (15, b'd', b'p') => 14,
        (15, b's', b'l') => 54,
        (16, b'i', b'n') => 25,
        (16, b's', b'e') => 65,
        _ => return None,
    };
    same_short(WELL_KNOWN[index].as_bytes(), b).then_some(Sym(index as u32))
}

/// `a == b` for strings of at most 16 bytes (longer ones are compared as
/// usual), in two overlapping word loads instead of a call to `memcmp`,
/// which costs more than the comparison itself.
#[inline]
pub(super) fn same_short(a: &[u8], b: &[u8]) -> bool {
    let n = a.len();
    if n != b.len() {
        return false;
    }
    let word = |s: &[u8], at: usize| s.get(at..at + 8).and_then(|w| w.try_into().ok()).map(u64::from_le_bytes);
    let half = |s: &[u8], at: usize| s.get(at..at + 4).and_then(|w| w.try_into().ok()).map(u32::from_le_bytes);
    match n {
        8..=16 => word(a, 0) == word(b, 0) && word(a, n - 8) == word(b, n - 8),
        4..=7 => half(a, 0) == half(b, 0) && half(a, n - 4) == half(b, n - 4),
        0..=3 => a.iter().zip(b).all(|(x, y)| x == y),
        _ => a == b,
    }
}

/// A string interner. Strings are never removed. The [`WELL_KNOWN`] ones
/// are there from the start without being stored: their symbols come first.
/// The others are stored once each; the table holds only their symbols.
#[derive(Clone, Default)]
pub(crate) struct Interner {
    table: hashbrown::HashTable<Sym>,
    /// The strings after the well-known ones, end to end (one allocation
    /// for all, not one each)...
    text: String,
    /// ...and where each ends in `text`.
    ends: Vec<usize>,
}

fn hash(s: &str) -> u64 {
    FxBuildHasher.hash_one(s)
}

impl Interner {
    #[inline]
    pub(crate) fn intern(&mut self, s: &str) -> Sym {
        match well_known(s.as_bytes()) {
            Some(sym) => sym,
            None => self.intern_other(s),
        }
    }

    /// [`Interner::intern`] of a name the reader found in UTF-8 text
    /// (bytes that are not UTF-8, which the reader never hands over, are
    /// interned as their lossy conversion).
    #[inline]
    pub(crate) fn intern_bytes(&mut self, b: &[u8]) -> Sym {
        match well_known(b) {
            Some(sym) => sym,
            None => self.intern_other(&String::from_utf8_lossy(b)),
        }
    }

    /// The `i`-th string after the well-known ones.
    #[inline]
    fn other(&self, i: usize) -> &str {
        let start = match i {
            0 => 0,
            _ => self.ends.get(i - 1).copied().unwrap_or(0),
        };
        let end = self.ends.get(i).copied().unwrap_or(start);
        self.text.get(start..end).unwrap_or("")
    }

    /// [`Interner::intern`] of a string that is not well-known.
    fn intern_other(&mut self, s: &str) -> Sym {
        let h = hash(s);
        if let Some(&sym) = self.table.find(h, |sym| self.other(sym.0 as usize - WELL_KNOWN.len()) == s) {
            return sym;
        }
        let index = WELL_KNOWN.len() + self.ends.len();
        // A symbol per distinct name: 2^32 of them is 2^32 names of a byte at least.
        #[allow(clippy::expect_used, reason = "fewer than 2^32 distinct names (above)")]
        let sym = Sym(u32::try_from(index).expect("interner overflow"));
        self.text.push_str(s);
        self.ends.push(self.text.len());
        let (text, ends) = (&self.text, &self.ends);
        self.table.insert_unique(h, sym, |sym| {
            let i = sym.0 as usize - WELL_KNOWN.len();
            let start = if i == 0 { 0 } else { ends[i - 1] };
            hash(&text[start..ends[i]])
        });
        sym
    }

    #[inline]
    pub(crate) fn get(&self, s: &str) -> Option<Sym> {
        well_known(s.as_bytes())
            .or_else(|| self.table.find(hash(s), |sym| self.other(sym.0 as usize - WELL_KNOWN.len()) == s).copied())
    }

    #[inline]
    pub(crate) fn resolve(&self, sym: Sym) -> &str {
        let index = sym.0 as usize;
        match WELL_KNOWN.get(index) {
            Some(s) => s,
            None => self.other(index - WELL_KNOWN.len()),
        }
    }
}

/// A cache in front of an [`Interner`] for the names a reader meets, which
/// are few and repeat all the time: every short name (at most 16 bytes)
/// is known by its bytes as two words and its length, so a name seen
/// before is found with one hash of those words and one comparison, with
/// no look at its text and no match on the well-known strings.
pub(crate) struct NameCache {
    slots: Box<[CacheSlot; CACHE_SLOTS]>,
}

const CACHE_SLOTS: usize = 128;

#[derive(Copy, Clone, Default)]
struct CacheSlot {
    words: (u64, u64),
    /// 0: empty.
    len: u32,
    sym: u32,
}

impl Default for NameCache {
    fn default() -> Self {
        NameCache { slots: Box::new([CacheSlot::default(); CACHE_SLOTS]) }
    }
}

/// The bytes `text[start..start + len]`, `len` at most 16, as two words
/// padded with zeros; `None` for longer names or where eight bytes from
/// `start` (and `start + 8`) do not fit in `text`.
#[inline]
fn name_words(text: &[u8], start: usize, len: usize) -> Option<(u64, u64)> {
    let word = |at: usize| text.get(at..at + 8).map(|w| u64::from_le_bytes(w.try_into().unwrap_or_default()));
    let low = |n: usize| if n >= 8 { u64::MAX } else { (1u64 << (8 * n)) - 1 };
    match len {
        1..=8 => Some((word(start)? & low(len), 0)),
        9..=16 => Some((word(start)?, word(start + 8)? & low(len - 8))),
        _ => None,
    }
}

impl NameCache {
    /// The symbol of `text[start..end]` in `interner`.
    #[inline(always)]
    pub(crate) fn intern(&mut self, interner: &mut Interner, text: &[u8], start: usize, end: usize) -> Sym {
        let name = text.get(start..end).unwrap_or_default();
        let Some(words) = name_words(text, start, name.len()) else {
            return interner.intern_bytes(name);
        };
        let hash = (words.0 ^ words.1.rotate_left(29) ^ name.len() as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let slot = &mut self.slots[(hash >> 57) as usize % CACHE_SLOTS];
        if slot.len == name.len() as u32 && slot.words == words {
            return Sym(slot.sym);
        }
        let sym = interner.intern_bytes(name);
        *slot = CacheSlot { words, len: name.len() as u32, sym: sym.0 };
        sym
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_name_cache_gives_the_interners_symbols() {
        // Names of every length around the word boundaries, some sharing
        // their first sixteen bytes or a prefix, each read twice (the
        // second time from the cache), at the end of the text too.
        let names: Vec<String> = (1..24)
            .flat_map(|n| [format!("{:a<n$}", ""), format!("{:b<n$}", "x"), format!("uimin{n}")])
            .chain(["type", "value", "name", "nodename", "interfacename"].map(String::from))
            .collect();
        let text = names.join(" ");
        let mut spans = Vec::new();
        let mut at = 0;
        for name in &names {
            spans.push((at, at + name.len()));
            at += name.len() + 1;
        }
        let mut plain = Interner::default();
        let mut cached = Interner::default();
        let mut cache = NameCache::default();
        for _ in 0..2 {
            for &(start, end) in &spans {
                let expect = plain.intern(&text[start..end]);
                assert_eq!(cache.intern(&mut cached, text.as_bytes(), start, end), expect, "{}", &text[start..end]);
            }
        }
    }

    #[test]
    fn the_named_symbols_are_those_of_their_strings() {
        let mut interner = Interner::default();
        assert_eq!(interner.intern("type"), Sym::TYPE);
        assert_eq!(interner.intern("value"), Sym::VALUE);
        assert_eq!(interner.intern("nodename"), Sym::NODENAME);
        assert_eq!(interner.intern("nodegraph"), Sym::NODEGRAPH);
        assert_eq!(interner.intern("output"), Sym::OUTPUT);
        assert_eq!(interner.intern("interfacename"), Sym::INTERFACENAME);
        assert_eq!(interner.intern("nodedef"), Sym::NODEDEF);
        assert_eq!(interner.intern("namespace"), Sym::NAMESPACE);
    }

    #[test]
    fn well_known_strings_have_their_positions() {
        let mut interner = Interner::default();
        for (i, s) in WELL_KNOWN.iter().enumerate() {
            assert_eq!(well_known(s.as_bytes()), Some(Sym(i as u32)));
            assert_eq!(interner.intern(s), Sym(i as u32));
            assert_eq!(interner.resolve(Sym(i as u32)), *s);
        }
        // Same length and end bytes as well-known strings, different middles.
        for s in ["tyqe", "vaxue", "uinXme", "nodenXme", "interfacenXme", "standard_surfXce"] {
            assert_eq!(well_known(s.as_bytes()), None, "{s}");
        }
        let other = interner.intern("texcoord");
        assert_eq!(other, Sym(WELL_KNOWN.len() as u32));
        assert_eq!(interner.get("texcoord"), Some(other));
        assert_eq!(interner.get("absent"), None);
    }
}
