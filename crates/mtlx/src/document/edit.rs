//! Mutations of the arena: every change to a document goes through here,
//! described to the derived tables as one [`Change`] each (see
//! [`super::change`]), so they and the revision counter are always right.

use super::change::{Change, Phase};
use super::interner::{NameCache, Sym};
use super::{AttrData, AttrRange, Document, ElementData, ElementId, ElementKind, FLAG_REMOVED, NO_FILE, TextRef};
use crate::source::{FileId, SourceFile, Span};

/// An edit the document refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EditError {
    /// The id is removed or out of range.
    #[error("element {0:?} does not exist")]
    NoSuchElement(ElementId),
    /// A sibling already has the name.
    #[error("name '{name}' is already taken in '{scope}'")]
    NameTaken {
        /// The name.
        name: String,
        /// The path of the scope ("" for the document).
        scope: String,
    },
    /// The name is not a valid MaterialX name.
    #[error("'{0}' is not a valid element name")]
    InvalidName(String),
    /// The category is not an XML name, so the element could not be
    /// written as a tag (`standard'surface`).
    #[error("'{0}' is not a valid element category (an XML name)")]
    InvalidCategory(String),
    /// The element cannot be moved or removed (the document itself, or into
    /// its own subtree).
    #[error("{0}")]
    Refused(String),
}

/// For [`Document::copy_from_rewriting`]: puts the attributes a copy of a
/// source element gets into the (empty) vector and returns `true`, or
/// returns `false` for the source's own. One vector serves a whole copy.
pub(crate) type Rewrite<'r, 'a> = &'r mut dyn FnMut(ElementId, &mut Vec<(&'a str, &'a str)>) -> bool;

/// Where a new child goes among its siblings.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Position {
    /// After the last child.
    Last,
    /// Before the first child.
    First,
    /// Just before this sibling.
    Before(ElementId),
    /// Just after this sibling.
    After(ElementId),
}

impl Document {
    fn data_mut(&mut self, id: ElementId) -> &mut ElementData {
        &mut self.elements[id.index()]
    }

    fn check_live(&self, id: ElementId) -> Result<(), EditError> {
        if self.is_live(id) { Ok(()) } else { Err(EditError::NoSuchElement(id)) }
    }

    pub(crate) fn file_mut(&mut self, id: FileId) -> &mut SourceFile {
        &mut self.files[id.index()]
    }

    /// Registers a source file and returns its id.
    pub(crate) fn add_file(&mut self, file: SourceFile) -> FileId {
        self.files.push(file);
        FileId((self.files.len() - 1) as u32)
    }

    /// Appends a new element under `parent` with no checks on the name: the
    /// reader's entry point. A name already taken in the scope marks the new
    /// element as a duplicate.
    pub(crate) fn push_raw(
        &mut self,
        parent: ElementId,
        kind: ElementKind,
        category: &str,
        name: &str,
        origin: Option<(FileId, Span)>,
    ) -> ElementId {
        let name_ref = self.store_text(name);
        self.push_read(parent, kind, category, name_ref, origin)
    }

    /// [`Document::push_raw`] with the name (or content) already in the
    /// text buffer.
    pub(crate) fn push_read(
        &mut self,
        parent: ElementId,
        kind: ElementKind,
        category: &str,
        name_ref: TextRef,
        origin: Option<(FileId, Span)>,
    ) -> ElementId {
        let attrs_start = self.attrs.len();
        let category = self.symbols.intern(category);
        self.push_read_with_attrs(parent, kind, category, name_ref, origin, attrs_start)
    }

    /// The symbol of the name `text[start..end]`, through the reader's cache.
    #[inline]
    pub(crate) fn intern_read(&mut self, cache: &mut NameCache, text: &[u8], start: usize, end: usize) -> Sym {
        cache.intern(&mut self.symbols, text, start, end)
    }

    /// How many attribute records the document holds: where the records
    /// that [`Document::push_attr_of_next`] appends start.
    pub(crate) fn attr_records(&self) -> usize {
        self.attrs.len()
    }

    /// [`Document::push_read`] of an element whose attributes are the
    /// records from `attrs_start` to the end, which
    /// [`Document::push_attr_of_next`] appended.
    pub(crate) fn push_read_with_attrs(
        &mut self,
        parent: ElementId,
        kind: ElementKind,
        category: Sym,
        name_ref: TextRef,
        origin: Option<(FileId, Span)>,
        attrs_start: usize,
    ) -> ElementId {
        let id = self.push_unindexed(parent, kind, category, name_ref, origin, attrs_start);
        // Reading is no edit (no revision), but a name index built before
        // (a look-up while includes are read) must see the element.
        self.tell_names(Phase::After, Change::Added(id));
        id
    }

    /// Appends a new element last under `parent`, telling no derived
    /// table: the caller tells them of the whole subtree it makes.
    fn push_unindexed(
        &mut self,
        parent: ElementId,
        kind: ElementKind,
        category: Sym,
        name_ref: TextRef,
        origin: Option<(FileId, Span)>,
        attrs_start: usize,
    ) -> ElementId {
        let attrs = AttrRange { start: attrs_start as u32, len: (self.attrs.len() - attrs_start) as u32 };
        let (file, span) = origin.map_or((NO_FILE, Span::default()), |(f, s)| (f.0, s));
        let id = ElementId::from_index(self.elements.len());
        // Linked last under `parent` as it is made (what `link` does for
        // `Position::Last`, without looking the new element up again).
        let prev = self.data(parent).last_child;
        self.elements.push(ElementData {
            kind,
            flags: 0,
            category,
            name: name_ref,
            attrs,
            parent: Some(parent),
            first_child: None,
            last_child: None,
            prev,
            next: None,
            file,
            span,
            include: None,
            names: Default::default(),
        });
        match prev {
            Some(p) => self.data_mut(p).next = Some(id),
            None => self.data_mut(parent).first_child = Some(id),
        }
        self.data_mut(parent).last_child = Some(id);
        id
    }

    /// Appends an attribute during reading: no look-up for an existing one
    /// (XML forbids repeated attributes, and the reader checks that).
    pub(crate) fn push_attr_raw(&mut self, id: ElementId, name: &str, value: &str, span: Span) {
        let value = self.store_text(value);
        self.push_attr_read(id, name, value, span);
    }

    /// [`Document::push_attr_raw`] with the value already in the text buffer.
    #[inline]
    pub(crate) fn push_attr_read(&mut self, id: ElementId, name: &str, value: TextRef, span: Span) {
        let sym = self.symbols.intern(name);
        self.ensure_attrs_at_end(id);
        self.attrs.push(AttrData::new(sym, value, span));
        self.data_mut(id).attrs.len += 1;
    }

    /// Appends an attribute record for the element the reader pushes next
    /// (with [`Document::push_read_with_attrs`]), so that the records are
    /// written once, in place. `seen` gathers the names of the element's
    /// records; returns `false` if this one repeats a common name, which
    /// XML forbids (repeated rare names are found by
    /// [`Document::repeats_rare_attribute`]).
    #[inline]
    pub(crate) fn push_attr_of_next(&mut self, sym: Sym, value: TextRef, span: Span, seen: &mut AttrNames) -> bool {
        self.attrs.push(AttrData::new(sym, value, span));
        seen.add(sym)
    }

    /// Whether two of the records from `start` to the end have one name,
    /// once [`AttrNames`] saw a rare one.
    pub(crate) fn repeats_rare_attribute(&self, start: usize) -> bool {
        let attrs = self.attrs.get(start..).unwrap_or_default();
        if attrs.len() <= 16 {
            return (1..attrs.len())
                .any(|i| attrs[i].name.0 >= 128 && attrs[..i].iter().any(|a| a.name == attrs[i].name));
        }
        let mut names = rustc_hash::FxHashSet::default();
        attrs.iter().filter(|a| a.name.0 >= 128).any(|a| !names.insert(a.name))
    }

    pub(crate) fn set_include_origin(&mut self, id: ElementId, include: ElementId) {
        self.data_mut(id).include = Some(include);
    }

    /// Moves an element's attribute records to the end of the attribute
    /// vector, so one more can be pushed. Amortised O(1) for the element
    /// being built; the old records become garbage.
    #[inline]
    fn ensure_attrs_at_end(&mut self, id: ElementId) {
        let r = self.data(id).attrs;
        if (r.start + r.len) as usize == self.attrs.len() {
            return;
        }
        let start = self.attrs.len() as u32;
        self.attrs.extend_from_within(r.start as usize..(r.start + r.len) as usize);
        self.data_mut(id).attrs = AttrRange { start, len: r.len };
    }

    fn link(&mut self, id: ElementId, parent: ElementId, pos: Position) {
        let (prev, next) = match pos {
            Position::Last => (self.data(parent).last_child, None),
            Position::First => (None, self.data(parent).first_child),
            Position::Before(s) => (self.data(s).prev, Some(s)),
            Position::After(s) => (Some(s), self.data(s).next),
        };
        {
            let d = self.data_mut(id);
            d.parent = Some(parent);
            d.prev = prev;
            d.next = next;
        }
        match prev {
            Some(p) => self.data_mut(p).next = Some(id),
            None => self.data_mut(parent).first_child = Some(id),
        }
        match next {
            Some(n) => self.data_mut(n).prev = Some(id),
            None => self.data_mut(parent).last_child = Some(id),
        }
    }

    fn unlink(&mut self, id: ElementId) {
        let (parent, prev, next) = {
            let d = self.data(id);
            (d.parent, d.prev, d.next)
        };
        let Some(parent) = parent else { return };
        match prev {
            Some(p) => self.data_mut(p).next = next,
            None => self.data_mut(parent).first_child = next,
        }
        match next {
            Some(n) => self.data_mut(n).prev = prev,
            None => self.data_mut(parent).last_child = prev,
        }
        let d = self.data_mut(id);
        d.prev = None;
        d.next = None;
    }

    fn check_position(&self, parent: ElementId, pos: Position) -> Result<(), EditError> {
        match pos {
            Position::Before(s) | Position::After(s) => {
                self.check_live(s)?;
                if self.parent(s) != Some(parent) {
                    return Err(EditError::Refused(format!("{s:?} is not a child of {parent:?}")));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    fn path_or_document(&self, id: ElementId) -> String {
        if id == ElementId::ROOT { String::new() } else { self.path(id) }
    }

    /// Adds a new element `<category name=...>` under `parent` at `pos`.
    ///
    /// The kind follows MaterialX's registry ([`ElementKind::classify`]). The
    /// name must be free in the scope; an empty name gets one made from the
    /// category (`input1`, `input2`...), as MaterialX's `addChild` does.
    /// Valid-name rules are the validator's business, except that a name
    /// with a `/` is refused, since it would break paths.
    pub fn add_element(
        &mut self,
        parent: ElementId,
        category: &str,
        name: &str,
        pos: Position,
    ) -> Result<ElementId, EditError> {
        let id = self.new_element(parent, category, name, pos)?;
        self.changed(Change::Added(id));
        Ok(id)
    }

    /// [`Document::add_element`] without telling the derived tables: the
    /// caller tells them once the element's subtree is complete.
    fn new_element(
        &mut self,
        parent: ElementId,
        category: &str,
        name: &str,
        pos: Position,
    ) -> Result<ElementId, EditError> {
        self.check_live(parent)?;
        self.check_position(parent, pos)?;
        if name.contains('/') {
            return Err(EditError::InvalidName(name.to_owned()));
        }
        if !is_xml_name(category) {
            return Err(EditError::InvalidCategory(category.to_owned()));
        }
        // No element is nameless: as MaterialX's addChild, an empty name
        // becomes the category and a number, unique in the scope (the
        // reader names unnamed elements the same way).
        let generated;
        let name = if name.is_empty() {
            generated = self.unique_child_name(parent, &format!("{category}1"));
            generated.as_str()
        } else {
            name
        };
        if self.child(parent, name).is_some() {
            return Err(EditError::NameTaken { name: name.to_owned(), scope: self.path_or_document(parent) });
        }
        let kind = ElementKind::classify(category, self.kind(parent));
        Ok(self.push_new(parent, kind, category, name, pos))
    }

    /// A new element under `parent` at `pos`, told to no derived table.
    fn push_new(
        &mut self,
        parent: ElementId,
        kind: ElementKind,
        category: &str,
        text: &str,
        pos: Position,
    ) -> ElementId {
        let name_ref = self.store_text(text);
        let category = self.symbols.intern(category);
        let attrs_start = self.attrs.len();
        let id = self.push_unindexed(parent, kind, category, name_ref, None, attrs_start);
        if pos != Position::Last {
            self.unlink(id);
            self.link(id, parent, pos);
        }
        id
    }

    /// Adds a comment (`<!--text-->`) under `parent` at `pos`.
    pub fn add_comment(&mut self, parent: ElementId, text: &str, pos: Position) -> Result<ElementId, EditError> {
        self.add_trivia(parent, ElementKind::Comment, "comment", text, pos)
    }

    pub(crate) fn add_trivia(
        &mut self,
        parent: ElementId,
        kind: ElementKind,
        category: &str,
        content: &str,
        pos: Position,
    ) -> Result<ElementId, EditError> {
        let id = self.new_trivia(parent, kind, category, content, pos)?;
        self.changed(Change::Added(id));
        Ok(id)
    }

    /// [`Document::add_trivia`] without telling the derived tables.
    fn new_trivia(
        &mut self,
        parent: ElementId,
        kind: ElementKind,
        category: &str,
        content: &str,
        pos: Position,
    ) -> Result<ElementId, EditError> {
        self.check_live(parent)?;
        self.check_position(parent, pos)?;
        Ok(self.push_new(parent, kind, category, content, pos))
    }

    /// Sets attribute `name` to `value`, keeping its place if it exists,
    /// appending it otherwise. `name` itself is not an attribute: use
    /// [`Document::rename`].
    pub fn set_attribute(&mut self, id: ElementId, name: &str, value: &str) -> Result<(), EditError> {
        self.check_live(id)?;
        if name == "name" {
            return self.rename(id, value);
        }
        self.changing(Change::Attribute { id, name });
        self.put_attribute(id, name, value);
        self.changed(Change::Attribute { id, name });
        Ok(())
    }

    /// Stores attribute `name` in its place, or at the end when it is new;
    /// the indexes are the caller's to keep.
    fn put_attribute(&mut self, id: ElementId, name: &str, value: &str) {
        let sym = self.symbols.intern(name);
        let value_ref = self.store_text(value);
        let r = self.data(id).attrs;
        let slice = &mut self.attrs[r.start as usize..(r.start + r.len) as usize];
        if let Some(a) = slice.iter_mut().find(|a| a.name == sym) {
            a.value = value_ref;
            a.value_start = 0;
        } else {
            self.ensure_attrs_at_end(id);
            self.attrs.push(AttrData::new(sym, value_ref, Span::default()));
            self.data_mut(id).attrs.len += 1;
        }
    }

    /// Drops attribute `name`, keeping the others' order; whether it was
    /// there. The indexes are the caller's to keep.
    fn drop_attribute(&mut self, id: ElementId, name: &str) -> bool {
        let Some(sym) = self.symbols.get(name) else { return false };
        let r = self.data(id).attrs;
        let slice = &mut self.attrs[r.start as usize..(r.start + r.len) as usize];
        let Some(pos) = slice.iter().position(|a| a.name == sym) else { return false };
        slice[pos..].rotate_left(1);
        self.data_mut(id).attrs.len -= 1;
        true
    }

    /// Removes the attributes `remove` names, then sets each of `set`, as
    /// that sequence of [`remove_attribute`](Self::remove_attribute) and
    /// [`set_attribute`](Self::set_attribute) calls would (a removed and
    /// re-set attribute goes to the end), with the port unregistered from
    /// the connection index once and registered again once, however many
    /// binding attributes change (one [`Change::Rebound`]): reconnecting a
    /// port is one index update, not one per attribute. `name` cannot be
    /// set this way.
    pub(crate) fn rebind(&mut self, id: ElementId, remove: &[&str], set: &[(&str, &str)]) -> Result<(), EditError> {
        self.check_live(id)?;
        if set.iter().any(|(k, _)| *k == "name") {
            return Err(EditError::Refused("a rebinding does not rename: use rename".into()));
        }
        let change = Change::Rebound { id, removed: remove, set };
        self.changing(change);
        for name in remove {
            self.drop_attribute(id, name);
        }
        for (name, value) in set {
            self.put_attribute(id, name, value);
        }
        self.changed(change);
        Ok(())
    }

    /// Removes attribute `name`; returns whether it was there.
    pub fn remove_attribute(&mut self, id: ElementId, name: &str) -> Result<bool, EditError> {
        self.check_live(id)?;
        if !self.has_attribute(id, name) {
            return Ok(false);
        }
        self.changing(Change::Attribute { id, name });
        self.drop_attribute(id, name);
        self.changed(Change::Attribute { id, name });
        Ok(true)
    }

    /// Renames an element; the new name must be free among its siblings.
    /// References to the element elsewhere are not touched (that is the
    /// editing layer's job, through the connections module).
    pub fn rename(&mut self, id: ElementId, new_name: &str) -> Result<(), EditError> {
        self.check_live(id)?;
        if id == ElementId::ROOT {
            return Err(EditError::Refused("the document has no name".into()));
        }
        if self.name(id) == new_name {
            return Ok(());
        }
        if new_name.contains('/') || new_name.is_empty() {
            return Err(EditError::InvalidName(new_name.to_owned()));
        }
        let parent = self.parent(id).unwrap_or(ElementId::ROOT);
        if self.child(parent, new_name).is_some() {
            return Err(EditError::NameTaken { name: new_name.to_owned(), scope: self.path_or_document(parent) });
        }
        self.changing(Change::Renamed(id));
        let r = self.store_text(new_name);
        self.data_mut(id).name = r;
        self.changed(Change::Renamed(id));
        Ok(())
    }

    /// Removes an element and its whole subtree. Their ids become tombstones.
    pub fn remove(&mut self, id: ElementId) -> Result<(), EditError> {
        self.check_live(id)?;
        if id == ElementId::ROOT {
            return Err(EditError::Refused("the document itself cannot be removed".into()));
        }
        self.changing(Change::Removed(id));
        self.unlink(id);
        // Every element of the subtree, trivia included, along the links
        // (which flagging leaves as they are).
        let mut cur = Some(id);
        while let Some(c) = cur {
            cur = self.next_in_subtree(c, id);
            self.data_mut(c).flags |= FLAG_REMOVED;
        }
        self.changed(Change::Removed(id));
        Ok(())
    }

    /// The element after `cur` in a pre-order walk of the subtree of
    /// `top`, trivia included.
    fn next_in_subtree(&self, cur: ElementId, top: ElementId) -> Option<ElementId> {
        if let Some(child) = self.data(cur).first_child {
            return Some(child);
        }
        let mut at = cur;
        while at != top {
            let d = self.data(at);
            if let Some(next) = d.next {
                return Some(next);
            }
            at = d.parent?;
        }
        None
    }

    /// Moves an element (with its subtree) under `new_parent` at `pos`,
    /// keeping its id and origin. Its name must be free in the new scope.
    pub fn move_element(&mut self, id: ElementId, new_parent: ElementId, pos: Position) -> Result<(), EditError> {
        self.check_live(id)?;
        self.check_live(new_parent)?;
        self.check_position(new_parent, pos)?;
        if id == ElementId::ROOT {
            return Err(EditError::Refused("the document cannot be moved".into()));
        }
        let mut cur = Some(new_parent);
        while let Some(c) = cur {
            if c == id {
                return Err(EditError::Refused("an element cannot move into itself".into()));
            }
            cur = self.parent(c);
        }
        if let Position::Before(s) | Position::After(s) = pos {
            if s == id {
                return Ok(());
            }
        }
        let same_scope = self.parent(id) == Some(new_parent);
        if !same_scope && !self.kind(id).is_trivia() {
            let name = self.name(id);
            if self.child(new_parent, name).is_some() {
                return Err(EditError::NameTaken { name: name.to_owned(), scope: self.path_or_document(new_parent) });
            }
        }
        let change = Change::Moved { id, from: self.parent(id).unwrap_or(ElementId::ROOT), to: new_parent };
        self.changing(change);
        self.unlink(id);
        self.link(id, new_parent, pos);
        self.changed(change);
        Ok(())
    }

    /// Copies element `src` of document `from` (possibly another document,
    /// such as the data library) with its subtree under `parent` at `pos`,
    /// named `name`. Trivia are copied too. The copies have no source origin.
    pub fn copy_from(
        &mut self,
        from: &Document,
        src: ElementId,
        parent: ElementId,
        name: &str,
        pos: Position,
    ) -> Result<ElementId, EditError> {
        self.copy_with(from, src, parent, name, pos, None, None)
    }

    /// As [`Document::copy_from`], but each copied element takes the
    /// attributes `rewrite` gives for its source element, when it gives
    /// some (in place of the source's own): a copy that is to be rewired
    /// is written once, in its final form.
    pub(crate) fn copy_from_rewriting(
        &mut self,
        from: &Document,
        src: ElementId,
        parent: ElementId,
        name: &str,
        pos: Position,
        rewrite: Rewrite<'_, '_>,
    ) -> Result<ElementId, EditError> {
        self.copy_with(from, src, parent, name, pos, None, Some(rewrite))
    }

    /// As [`Document::copy_from`], but the copies keep their origins: the
    /// source files of `from` are registered in this document as needed.
    pub fn copy_from_keeping_origin(
        &mut self,
        from: &Document,
        src: ElementId,
        parent: ElementId,
        name: &str,
        pos: Position,
    ) -> Result<ElementId, EditError> {
        let mut map = Vec::with_capacity(from.files.len());
        for f in &from.files {
            // The same shared text and the same path bytes: a clone of the
            // file (comparing paths as `Path`s parses them into components,
            // and this runs for every element copied).
            let existing = self.files.iter().position(|mine| {
                std::ptr::eq(mine.text(), f.text()) && mine.path().as_os_str() == f.path().as_os_str()
            });
            let id = match existing {
                Some(i) => FileId(i as u32),
                None => self.add_file(f.clone()),
            };
            map.push(id);
        }
        self.copy_with(from, src, parent, name, pos, Some(&map), None)
    }

    #[allow(clippy::too_many_arguments)]
    fn copy_with(
        &mut self,
        from: &Document,
        src: ElementId,
        parent: ElementId,
        name: &str,
        pos: Position,
        files: Option<&[FileId]>,
        mut rewrite: Option<Rewrite<'_, '_>>,
    ) -> Result<ElementId, EditError> {
        if !from.is_live(src) {
            return Err(EditError::NoSuchElement(src));
        }
        let top = if from.kind(src).is_trivia() {
            self.new_trivia(parent, from.kind(src), from.category(src), from.content(src), pos)?
        } else {
            self.new_element(parent, from.category(src), name, pos)?
        };
        // Keep the source's kind: a copied node stays a node even if its
        // category would classify differently under the new parent.
        self.data_mut(top).kind = from.kind(src);
        // Iterative copy: (source, destination) pairs still to fill.
        let mut work = vec![(src, top)];
        let mut rewritten = Vec::new();
        while let Some((s, d)) = work.pop() {
            self.copy_origin(from, s, d, files);
            rewritten.clear();
            if rewrite.as_mut().is_some_and(|r| r(s, &mut rewritten)) {
                for &(k, v) in &rewritten {
                    self.push_attr_raw(d, k, v, Span::default());
                }
            } else {
                for (k, v) in from.attributes(s) {
                    let span = if files.is_some() {
                        from.attribute_origin(s, k).map_or(Span::default(), |o| o.span)
                    } else {
                        Span::default()
                    };
                    self.push_attr_raw(d, k, v, span);
                }
            }
            for child in from.children_with_trivia(s) {
                let kind = from.kind(child);
                let text = if matches!(kind, ElementKind::Comment | ElementKind::Text) {
                    from.content(child)
                } else {
                    from.name(child)
                };
                let c = self.push_new(d, kind, from.category(child), text, Position::Last);
                work.push((child, c));
            }
        }
        // The derived tables are told once, of the whole copy.
        self.changed(Change::Added(top));
        Ok(top)
    }

    fn copy_origin(&mut self, from: &Document, s: ElementId, d: ElementId, files: Option<&[FileId]>) {
        let Some(map) = files else { return };
        let sd = from.data(s);
        if sd.file == NO_FILE {
            return;
        }
        if let Some(&f) = map.get(sd.file as usize) {
            let span = sd.span;
            let dd = self.data_mut(d);
            dd.file = f.0;
            dd.span = span;
        }
    }

    /// A name not yet taken among `parent`'s children, made from `base` as
    /// MaterialX's `createValidChildName` does: invalid characters become
    /// `_`, and a taken name has its trailing number incremented (`add1` →
    /// `add2`) or `2` appended.
    pub fn unique_child_name(&self, parent: ElementId, base: &str) -> String {
        let mut name: String =
            base.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == ':' { c } else { '_' }).collect();
        if name.is_empty() {
            name.push('_');
        }
        while self.child(parent, &name).is_some() {
            name = increment_name(&name);
        }
        name
    }

    /// Marks the element as coming from `file` at `span` (used by readers
    /// that build elements themselves).
    pub(crate) fn set_origin(&mut self, id: ElementId, file: FileId, span: Span) {
        let d = self.data_mut(id);
        d.file = file.0;
        d.span = span;
    }

    /// Changes the element's category (its tag) and nothing else: the kind
    /// stays, as MaterialX's `Element::setCategory` keeps the element's
    /// class (a node whose category changes is still a node).
    pub fn set_category(&mut self, id: ElementId, category: &str) -> Result<(), EditError> {
        self.check_live(id)?;
        self.check_category(id, category)?;
        self.changing(Change::Category(id));
        self.put_category(id, category);
        self.changed(Change::Category(id));
        Ok(())
    }

    /// Sets the element's category, told to no derived table.
    fn put_category(&mut self, id: ElementId, category: &str) {
        let sym = self.symbols.intern(category);
        self.data_mut(id).category = sym;
    }

    /// Whether element `id` may take category `category`.
    fn check_category(&self, id: ElementId, category: &str) -> Result<(), EditError> {
        if id == ElementId::ROOT || self.kind(id).is_trivia() {
            return Err(EditError::Refused(
                "only MaterialX elements below the document have a category to change".into(),
            ));
        }
        if !is_xml_name(category) {
            return Err(EditError::InvalidCategory(category.to_owned()));
        }
        Ok(())
    }

    /// Changes the element's category and gives it, and every descendant,
    /// the kind MaterialX's registry assigns under its parent, as
    /// `Element::changeChildCategory` does (it re-creates the child, and its
    /// subtree, with the new tag in the same place). Name, attributes,
    /// children, position, id and origin are kept.
    pub fn change_category(&mut self, id: ElementId, category: &str) -> Result<(), EditError> {
        self.check_live(id)?;
        self.check_category(id, category)?;
        // One change: the category and the kinds of the subtree, which the
        // tables see before and after as a whole.
        self.changing(Change::Category(id));
        self.put_category(id, category);
        let mut stack = vec![id];
        while let Some(cur) = stack.pop() {
            let parent_kind = self.parent(cur).map_or(ElementKind::Document, |p| self.kind(p));
            let kind = ElementKind::classify(self.category(cur), parent_kind);
            self.data_mut(cur).kind = kind;
            stack.extend(self.children_with_trivia(cur).filter(|&c| !self.kind(c).is_trivia()));
        }
        self.changed(Change::Category(id));
        Ok(())
    }

    /// Moves attribute `name` to position `index` among the element's
    /// attributes (clamped to the last place); returns whether it was there.
    pub fn move_attribute(&mut self, id: ElementId, name: &str, index: usize) -> Result<bool, EditError> {
        self.check_live(id)?;
        let Some(sym) = self.symbols.get(name) else { return Ok(false) };
        let r = self.data(id).attrs;
        let slice = &mut self.attrs[r.start as usize..(r.start + r.len) as usize];
        let Some(from) = slice.iter().position(|a| a.name == sym) else { return Ok(false) };
        let to = index.min(slice.len() - 1);
        self.changing(Change::Attribute { id, name });
        let slice = &mut self.attrs[r.start as usize..(r.start + r.len) as usize];
        if from > to {
            slice[to..=from].rotate_right(1);
        } else {
            slice[from..=to].rotate_left(1);
        }
        self.changed(Change::Attribute { id, name });
        Ok(true)
    }

    /// Replaces the text of a comment or text element.
    pub fn set_content(&mut self, id: ElementId, content: &str) -> Result<(), EditError> {
        self.check_live(id)?;
        if !matches!(self.kind(id), ElementKind::Comment | ElementKind::Text) {
            return Err(EditError::Refused("only comments and text have content".into()));
        }
        self.changing(Change::Content);
        let r: TextRef = self.store_text(content);
        self.data_mut(id).name = r;
        self.changed(Change::Content);
        Ok(())
    }
}

/// MaterialX's `incrementName`: bump the trailing digits, or append `2`.
pub fn increment_name(name: &str) -> String {
    // Built by hand, not with `format!`: flattening names every copy it
    // makes through here, and the formatting machinery was most of it.
    let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (stem, number) = name.split_at(name.len() - digits);
    let mut out = String::with_capacity(name.len() + 1);
    match number.parse::<u64>().ok().and_then(|n| n.checked_add(1)) {
        Some(next) if digits > 0 => {
            out.push_str(stem);
            push_decimal(&mut out, next);
        }
        _ => {
            out.push_str(name);
            out.push('2');
        }
    }
    out
}

/// Appends `n` in decimal.
fn push_decimal(out: &mut String, mut n: u64) {
    let mut digits = [0u8; 20];
    let mut at = digits.len();
    loop {
        at -= 1;
        digits[at] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend(digits[at..].iter().map(|&d| char::from(d)));
}

/// Whether `s` can be written as an XML tag name: a letter, `_` or `:`
/// first, then letters, digits, `.`, `-`, `_` or `:` (any non-ASCII
/// character counts as a letter, as XML allows most of them).
pub(crate) fn is_xml_name(s: &str) -> bool {
    let mut chars = s.chars();
    let Some(first) = chars.next() else { return false };
    let letter = |c: char| c.is_alphabetic() || c == '_' || c == ':' || !c.is_ascii();
    letter(first) && chars.all(|c| letter(c) || c.is_ascii_digit() || matches!(c, '.' | '-'))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc_with_graph() -> (Document, ElementId) {
        let mut doc = Document::new();
        let g = doc.add_element(ElementId::ROOT, "nodegraph", "g", Position::Last).unwrap();
        (doc, g)
    }

    #[test]
    fn unknown_tag_in_graph_is_a_node() {
        let (mut doc, g) = doc_with_graph();
        let n = doc.add_element(g, "image", "img", Position::Last).unwrap();
        assert_eq!(doc.kind(n), ElementKind::Node);
        let look = doc.add_element(ElementId::ROOT, "look", "l", Position::Last).unwrap();
        let other = doc.add_element(look, "image", "x", Position::Last).unwrap();
        assert_eq!(doc.kind(other), ElementKind::Generic);
    }

    #[test]
    fn names_are_unique_per_scope_and_found_by_hash() {
        let (mut doc, g) = doc_with_graph();
        let a = doc.add_element(g, "add", "a", Position::Last).unwrap();
        assert_eq!(doc.child(g, "a"), Some(a));
        assert!(matches!(doc.add_element(g, "add", "a", Position::Last), Err(EditError::NameTaken { .. })));
        // The same name in another scope is fine.
        let top = doc.add_element(ElementId::ROOT, "add", "a", Position::Last).unwrap();
        assert_eq!(doc.child(ElementId::ROOT, "a"), Some(top));
        doc.rename(a, "b").unwrap();
        assert_eq!(doc.child(g, "a"), None);
        assert_eq!(doc.child(g, "b"), Some(a));
    }

    #[test]
    fn duplicates_are_kept_and_promoted_on_removal() {
        let (mut doc, g) = doc_with_graph();
        let first = doc.push_raw(g, ElementKind::Node, "add", "a", None);
        let second = doc.push_raw(g, ElementKind::Node, "add", "a", None);
        assert!(!doc.is_duplicate(first));
        assert!(doc.is_duplicate(second));
        assert_eq!(doc.child(g, "a"), Some(first));
        doc.remove(first).unwrap();
        assert_eq!(doc.child(g, "a"), Some(second));
        assert!(!doc.is_duplicate(second));
    }

    #[test]
    fn attributes_keep_source_order_across_edits() {
        let (mut doc, g) = doc_with_graph();
        let n = doc.add_element(g, "add", "n", Position::Last).unwrap();
        doc.set_attribute(n, "type", "float").unwrap();
        let m = doc.add_element(g, "add", "m", Position::Last).unwrap();
        doc.set_attribute(m, "type", "color3").unwrap();
        // n's records are no longer last: adding one relocates them.
        doc.set_attribute(n, "xpos", "1").unwrap();
        doc.set_attribute(n, "ypos", "2").unwrap();
        doc.set_attribute(n, "type", "vector3").unwrap();
        let attrs: Vec<_> = doc.attributes(n).collect();
        assert_eq!(attrs, vec![("type", "vector3"), ("xpos", "1"), ("ypos", "2")]);
        assert!(doc.remove_attribute(n, "xpos").unwrap());
        let attrs: Vec<_> = doc.attributes(n).collect();
        assert_eq!(attrs, vec![("type", "vector3"), ("ypos", "2")]);
        assert_eq!(doc.attribute(m, "type"), Some("color3"));
    }

    #[test]
    fn removal_leaves_tombstones_and_unlinks() {
        let (mut doc, g) = doc_with_graph();
        let a = doc.add_element(g, "add", "a", Position::Last).unwrap();
        let i = doc.add_element(a, "input", "in1", Position::Last).unwrap();
        let b = doc.add_element(g, "add", "b", Position::Last).unwrap();
        doc.remove(a).unwrap();
        assert!(!doc.is_live(a));
        assert!(!doc.is_live(i));
        assert_eq!(doc.children_with_trivia(g).collect::<Vec<_>>(), vec![b]);
        assert_eq!(doc.child(g, "a"), None);
        assert_eq!(doc.set_attribute(a, "x", "1"), Err(EditError::NoSuchElement(a)));
    }

    #[test]
    fn positions_and_moves() {
        let (mut doc, g) = doc_with_graph();
        let a = doc.add_element(g, "add", "a", Position::Last).unwrap();
        let c = doc.add_element(g, "add", "c", Position::Last).unwrap();
        let b = doc.add_element(g, "add", "b", Position::Before(c)).unwrap();
        let z = doc.add_element(g, "add", "z", Position::First).unwrap();
        assert_eq!(doc.children_with_trivia(g).collect::<Vec<_>>(), vec![z, a, b, c]);
        doc.move_element(b, ElementId::ROOT, Position::Last).unwrap();
        assert_eq!(doc.children_with_trivia(g).collect::<Vec<_>>(), vec![z, a, c]);
        assert_eq!(doc.child(ElementId::ROOT, "b"), Some(b));
        assert_eq!(doc.child(g, "b"), None);
        assert!(doc.move_element(g, g, Position::Last).is_err());
    }

    #[test]
    fn category_changes_keep_or_reclassify_the_kind() {
        let (mut doc, g) = doc_with_graph();
        let n = doc.add_element(g, "compare", "c", Position::Last).unwrap();
        let p = doc.add_element(n, "parameter", "cutoff", Position::Last).unwrap();
        doc.set_attribute(p, "value", "0.5").unwrap();
        doc.set_category(n, "ifgreatereq").unwrap();
        assert_eq!(doc.category(n), "ifgreatereq");
        assert_eq!(doc.kind(n), ElementKind::Node);
        doc.change_category(p, "input").unwrap();
        assert_eq!(doc.kind(p), ElementKind::Input);
        assert_eq!(doc.attribute(p, "value"), Some("0.5"));
        assert_eq!(doc.child(n, "cutoff"), Some(p));
        // A generic element becoming a nodegraph makes its children nodes.
        let og = doc.add_element(ElementId::ROOT, "look", "og", Position::Last).unwrap();
        let inner = doc.add_element(og, "constant", "k", Position::Last).unwrap();
        assert_eq!(doc.kind(inner), ElementKind::Generic);
        doc.change_category(og, "nodegraph").unwrap();
        assert_eq!(doc.kind(og), ElementKind::NodeGraph);
        assert_eq!(doc.kind(inner), ElementKind::Node);
        assert!(doc.set_category(ElementId::ROOT, "x").is_err());
    }

    #[test]
    fn attributes_move_in_place() {
        let (mut doc, g) = doc_with_graph();
        let n = doc.add_element(g, "add", "n", Position::Last).unwrap();
        for (k, v) in [("a", "1"), ("b", "2"), ("c", "3")] {
            doc.set_attribute(n, k, v).unwrap();
        }
        assert!(doc.move_attribute(n, "c", 0).unwrap());
        assert_eq!(doc.attributes(n).map(|(k, _)| k).collect::<Vec<_>>(), ["c", "a", "b"]);
        assert!(doc.move_attribute(n, "c", 9).unwrap());
        assert_eq!(doc.attributes(n).map(|(k, _)| k).collect::<Vec<_>>(), ["a", "b", "c"]);
        assert!(!doc.move_attribute(n, "zz", 0).unwrap());
    }

    #[test]
    fn increment_name_follows_materialx() {
        assert_eq!(increment_name("add1"), "add2");
        assert_eq!(increment_name("add"), "add2");
        assert_eq!(increment_name("n09"), "n10");
        assert_eq!(increment_name("n0"), "n1");
        assert_eq!(increment_name("x18446744073709551615"), "x184467440737095516152");
        assert_eq!(increment_name("99"), "100");
        let (mut doc, g) = doc_with_graph();
        doc.add_element(g, "add", "add1", Position::Last).unwrap();
        doc.add_element(g, "add", "add2", Position::Last).unwrap();
        assert_eq!(doc.unique_child_name(g, "add1"), "add3");
        assert_eq!(doc.unique_child_name(g, "a b"), "a_b");
    }

    #[test]
    fn categories_must_be_xml_names() {
        // Found by the flattening fuzz target: an upgrade made a node whose
        // category came from an attribute (`node="standard'surface"`), and
        // the written tag did not read back.
        let (mut doc, g) = doc_with_graph();
        assert!(matches!(
            doc.add_element(g, "standard'surface", "s", Position::Last),
            Err(EditError::InvalidCategory(_))
        ));
        let n = doc.add_element(g, "standard_surface", "s", Position::Last).unwrap();
        assert!(doc.set_category(n, "").is_err());
        assert!(doc.set_category(n, "1node").is_err());
        assert!(doc.set_category(n, "ns:my-node.v2").is_ok());
    }

    #[test]
    fn an_empty_name_becomes_category_and_number() {
        // Found by the round-trip fuzz target: an upgrade made inputs with
        // no name, which read back under other names.
        let (mut doc, g) = doc_with_graph();
        let n = doc.add_element(g, "multiply", "m", Position::Last).unwrap();
        let first = doc.add_element(n, "input", "", Position::Last).unwrap();
        let second = doc.add_element(n, "input", "", Position::Last).unwrap();
        assert_eq!((doc.name(first), doc.name(second)), ("input1", "input2"));
    }
}

/// The names of one element's attribute records as the reader pushes them.
/// The common names have symbols below 128, so one bit each tells them
/// apart without looking at their text; rare names are only noted.
#[derive(Default)]
pub(crate) struct AttrNames {
    low: u64,
    high: u64,
    /// A name with a symbol of 128 or more was seen.
    pub(crate) rare: bool,
}

impl AttrNames {
    /// Notes `sym`; `false` if it is a common name noted before.
    #[inline]
    fn add(&mut self, sym: Sym) -> bool {
        let s = sym.0;
        let (seen, bit) = match s {
            0..64 => (&mut self.low, 1u64 << s),
            64..128 => (&mut self.high, 1u64 << (s - 64)),
            _ => {
                self.rare = true;
                return true;
            }
        };
        let fresh = *seen & bit == 0;
        *seen |= bit;
        fresh
    }
}
