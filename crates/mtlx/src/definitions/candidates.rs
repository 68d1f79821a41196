//! A cache of the nodedefs that pass every node-independent check.
//!
//! Of the checks `nodedef_match` makes on a candidate nodedef, all but the
//! exact input match depend only on the node's category, namespace, type,
//! version and the requested target, never on the node itself. Large
//! documents repeat the same few combinations thousands of times, so the
//! candidates surviving those checks are computed once per combination and
//! kept, in order, in the document's definition index.
//!
//! The survivors depend on attributes and children that the index's own
//! keys do not (a nodedef's `version`, its outputs' types) and on the data
//! library, so the index empties the cache when an edit touches a nodedef
//! or its children, or the library changes
//! ([`super::index::Staleness::Candidates`]).

use super::ElementRef;
use rustc_hash::FxHashMap;
use std::hash::BuildHasher;
use std::sync::{Arc, RwLock};

/// What the node-independent checks depend on, the target asked for aside:
/// everything but the inputs.
///
/// The one key of "which nodedefs can a node of this category, type and
/// version match": [`super::Definitions::candidate_key`] builds it; this
/// cache is keyed by it and a target, validation's per-run tables (which
/// ask for no target) by it alone, so that they hash and compare nothing
/// more than they need.
#[derive(Copy, Clone, Eq, Hash, Debug)]
pub(crate) struct CandidateKey<'k> {
    /// The nearest `namespace` of the node or its ancestors, if any.
    pub(crate) namespace: Option<&'k str>,
    pub(crate) category: &'k str,
    /// The node's `type`, "" when absent.
    pub(crate) node_type: &'k str,
    /// The node's `version`, "" when absent.
    pub(crate) version: &'k str,
}

impl PartialEq for CandidateKey<'_> {
    /// `==` field by field, through [`same`] (most versions are empty).
    fn eq(&self, other: &Self) -> bool {
        let namespace = match (self.namespace, other.namespace) {
            (None, None) => true,
            (Some(a), Some(b)) => same(a, b),
            _ => false,
        };
        namespace
            && same(self.category, other.category)
            && same(self.node_type, other.node_type)
            && same(self.version, other.version)
    }
}

/// The hash of a cache entry: its key and target.
fn hash_value(key: &CandidateKey<'_>, target: &str) -> u64 {
    rustc_hash::FxBuildHasher.hash_one((key, target))
}

/// One cached combination, with its key owned to tell hash collisions apart.
#[derive(Debug)]
struct Entry {
    namespace: Option<Box<str>>,
    category: Box<str>,
    node_type: Box<str>,
    version: Box<str>,
    target: Box<str>,
    survivors: Arc<[ElementRef]>,
}

impl Entry {
    fn matches(&self, key: &CandidateKey<'_>, target: &str) -> bool {
        let own = CandidateKey {
            namespace: self.namespace.as_deref(),
            category: &self.category,
            node_type: &self.node_type,
            version: &self.version,
        };
        own == *key && same(&self.target, target)
    }
}

/// `a == b`, without comparing the bytes of two empty strings: an empty
/// `Box<str>` points nowhere, and the vector `memcmp` some C libraries use
/// reads through that pointer under an empty mask, which the processor
/// handles as a fault to suppress, hundreds of cycles each time (most keys
/// have an empty version and target, so this was most of the cost of a
/// look-up).
#[inline]
pub(crate) fn same(a: &str, b: &str) -> bool {
    a.len() == b.len() && (a.is_empty() || a == b)
}

#[derive(Debug, Default)]
struct Contents {
    entries: FxHashMap<u64, Vec<Entry>>,
}

/// Surviving candidates per [`CandidateKey`] and target, for one document.
#[derive(Debug, Default)]
pub(super) struct CandidateCache {
    contents: RwLock<Contents>,
}

impl Clone for CandidateCache {
    /// A clone starts empty: it is rebuilt on first use.
    fn clone(&self) -> Self {
        CandidateCache::default()
    }
}

impl CandidateCache {
    /// The survivors for `key` and `target`, computed by `compute` when
    /// not cached.
    pub(super) fn get_or_compute(
        &self,
        key: &CandidateKey<'_>,
        target: &str,
        compute: impl FnOnce() -> Vec<ElementRef>,
    ) -> Arc<[ElementRef]> {
        let hash = hash_value(key, target);
        if let Ok(contents) = self.contents.read() {
            if let Some(entry) = contents.entries.get(&hash).and_then(|v| v.iter().find(|e| e.matches(key, target))) {
                return entry.survivors.clone();
            }
        }
        let survivors: Arc<[ElementRef]> = compute().into();
        // A poisoned lock only loses the caching, never the answer.
        if let Ok(mut contents) = self.contents.write() {
            let bucket = contents.entries.entry(hash).or_default();
            if !bucket.iter().any(|e| e.matches(key, target)) {
                bucket.push(Entry {
                    namespace: key.namespace.map(Into::into),
                    category: key.category.into(),
                    node_type: key.node_type.into(),
                    version: key.version.into(),
                    target: target.into(),
                    survivors: survivors.clone(),
                });
            }
        }
        survivors
    }
}
