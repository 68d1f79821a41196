//! Diagnostics: what validation reports, as plain data.
//!
//! A [`Diagnostic`] carries a [`Severity`], a stable [`Code`], a message that
//! reads on its own, the element it is about (id and name path), and where
//! that element (or the attribute at fault) is in its source: the byte span
//! for rendering and the 1-based line and column (columns count characters,
//! as [`SourceFile`](crate::SourceFile) does). Secondary [`Label`]s point at related elements
//! (the other members of a cycle, the upstream end of a mismatched
//! connection); notes add explanation.
//!
//! Nothing here prints: rendering (with source lines and carets) belongs to
//! the command line. Codes never change meaning once published; the full list
//! with what each one checks is [`Code::ALL`] and the project's
//! `docs/validation.md`.

use crate::document::{Document, ElementId};
use crate::source::{FileId, Origin};
use std::fmt;
use std::path::Path;

/// How serious a diagnostic is.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The document is invalid.
    Error,
    /// The document is valid but something in it is suspect or useless.
    Warning,
}

impl Severity {
    /// `"error"` or `"warning"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

macro_rules! codes {
    ($($(#[$meta:meta])* $variant:ident = $code:literal, $severity:ident, $summary:literal;)+) => {
        /// A stable diagnostic code: `MTLX-E###` for errors, `MTLX-W###` for
        /// warnings. The number groups rules by family: 0xx names and document
        /// structure, 1xx connections, 2xx nodes and definitions, 3xx
        /// nodegraphs, 4xx values and types, 5xx other elements.
        #[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[non_exhaustive]
        pub enum Code {
            $($(#[$meta])* $variant,)+
        }

        impl Code {
            /// Every code, in numeric order.
            pub const ALL: &'static [Code] = &[$(Code::$variant,)+];

            /// The code as printed: `MTLX-E101`.
            pub fn as_str(self) -> &'static str {
                match self { $(Code::$variant => $code,)+ }
            }

            /// The severity diagnostics with this code have.
            pub fn severity(self) -> Severity {
                match self { $(Code::$variant => Severity::$severity,)+ }
            }

            /// One line saying what the rule is.
            pub fn summary(self) -> &'static str {
                match self { $(Code::$variant => $summary,)+ }
            }

            /// The code with this printed form.
            pub fn parse(text: &str) -> Option<Code> {
                match text { $($code => Some(Code::$variant),)+ _ => None }
            }
        }
    };
}

codes! {
    /// A file that cannot be read, or is not well-formed MaterialX XML
    /// (reported by the command line; [`crate::validate::validate`] only
    /// sees documents that were read).
    Unreadable = "MTLX-E000", Error, "the file cannot be read, or is not well-formed MaterialX XML";
    /// A name with a character outside `[A-Za-z0-9_]`.
    InvalidName = "MTLX-E001", Error, "a name holds a character other than A-Z, a-z, 0-9 and _";
    /// A name starting with a digit.
    NameLeadingDigit = "MTLX-W002", Warning, "a name starts with a digit (the specification forbids it)";
    /// Two siblings with the same name.
    DuplicateName = "MTLX-E003", Error, "two siblings share a name";
    /// A `<materialx>` inside the document.
    NestedDocument = "MTLX-E004", Error, "a <materialx> element inside the document";
    /// A version that does not parse, or older than 1.0.
    UnsupportedVersion = "MTLX-E005", Error, "the document version is not a supported MaterialX version";
    /// A version newer than 1.39.
    FutureVersion = "MTLX-E006", Error, "the document version is newer than 1.39";
    /// `inherit` names nothing of the same category.
    InvalidInheritance = "MTLX-E007", Error, "inherit names no element of the same category";
    /// An `inherit` chain loops.
    InheritanceCycle = "MTLX-E008", Error, "an inherit chain comes back to itself";
    /// `<input>` directly in the document.
    DocumentInput = "MTLX-E009", Error, "an <input> at document scope (a document has no interface)";
    /// A document-scope node or compound nodegraph named like an element
    /// of the data library.
    LibraryNameTaken = "MTLX-W010", Warning, "a document-scope node or nodegraph has the name of a data library element (MaterialX then finds the library's element, and no connection to it resolves)";

    /// A connection names a node, nodegraph or output that is not in scope.
    DanglingConnection = "MTLX-E101", Error, "a connection names a node, nodegraph or output that is not in its scope";
    /// `output` names no output of the connected node or nodegraph.
    NoSuchOutput = "MTLX-E102", Error, "output names no output of the connected node or nodegraph";
    /// `output` on a connection to a single-output element.
    OutputOnSingleOutput = "MTLX-E103", Error, "output is given on a connection to a node or functional nodegraph with one output";
    /// A connection to a multi-output element without `output`.
    MissingOutputName = "MTLX-E104", Error, "a connection to a node or nodegraph with several outputs does not say which";
    /// The type arriving over a connection is not the port's type.
    ConnectionTypeMismatch = "MTLX-E105", Error, "the type that arrives over a connection differs from the port's type";
    /// A node input connected to its own node.
    SelfConnection = "MTLX-E106", Error, "a node's input connects to the node itself";
    /// A cycle in the graph.
    Cycle = "MTLX-E107", Error, "the graph has a cycle";
    /// More than one of value, nodename, nodegraph, interfacename, output.
    TooManyBindings = "MTLX-E108", Error, "an input has more than one binding (value, nodename, nodegraph, interfacename, output)";
    /// A node input with neither value nor connection.
    UnboundInput = "MTLX-E109", Error, "a node input has neither a value nor a connection";
    /// A uniform input fed by a varying output.
    UniformFromVarying = "MTLX-E110", Error, "a uniform input is connected to a varying output";
    /// `interfacename` on an element that is not an input or a token.
    InterfaceNameNotAllowed = "MTLX-E111", Error, "interfacename on an element other than an input or a token";
    /// `interfacename` names no interface input.
    NoSuchInterfaceInput = "MTLX-E112", Error, "interfacename names no input of the enclosing nodegraph's interface";
    /// The interface input has another type.
    InterfaceTypeMismatch = "MTLX-E113", Error, "an input bound by interfacename has another type than the interface input";
    /// An `<output>` connected by something other than `nodename`.
    OutputConnectionKind = "MTLX-E114", Error, "an <output> connects by nodename (and output) only";

    /// A node whose category has no nodedef at all.
    NoDefinition = "MTLX-W201", Warning, "a node's category has no definition (custom nodes may be declared elsewhere)";
    /// The category has nodedefs but none matches.
    NoMatchingDefinition = "MTLX-E202", Error, "no definition of the node's category matches its type, version and target";
    /// A node input its definition does not declare.
    UndeclaredInput = "MTLX-E203", Error, "a node input is not declared by the node's definition";
    /// A node input whose type differs from its declaration.
    InputTypeMismatch = "MTLX-E204", Error, "a node input's type differs from its declaration";
    /// Several outputs but the type is not `multioutput`.
    NotMultiOutput = "MTLX-E205", Error, "a node with several outputs is not of type multioutput";
    /// The node's type differs from its single output's.
    NodeTypeMismatch = "MTLX-E206", Error, "a node's type differs from its definition's output type";
    /// A node with no `type`.
    MissingType = "MTLX-E207", Error, "a node has no type";
    /// `nodedef` names no nodedef.
    NoSuchNodeDef = "MTLX-E208", Error, "the nodedef attribute names no nodedef";
    /// A node `<output>` its definition does not declare.
    UndeclaredOutput = "MTLX-E209", Error, "an output of a node or functional nodegraph is not declared by its definition";
    /// A nodedef with a `type` attribute.
    NodeDefType = "MTLX-E210", Error, "a nodedef has a type attribute instead of an explicit output";
    /// An implementation with a `version` attribute.
    ImplementationVersion = "MTLX-E211", Error, "an implementation has a version attribute";
    /// `defaultgeomprop` outside a definition or nodegraph.
    DefaultGeomPropNotAllowed = "MTLX-E212", Error, "defaultgeomprop on an input that is not a definition's or a nodegraph's";
    /// `defaultgeomprop` names no geompropdef.
    NoSuchGeomPropDef = "MTLX-E213", Error, "defaultgeomprop names no geompropdef";

    /// A nodegraph with a `version` attribute.
    NodeGraphVersion = "MTLX-E301", Error, "a nodegraph has a version attribute";
    /// A functional graph's output count differs from its nodedef's.
    NodeGraphOutputCount = "MTLX-E302", Error, "a functional nodegraph has another number of outputs than its nodedef";
    /// A functional graph's output type differs from its nodedef's.
    NodeGraphOutputType = "MTLX-E303", Error, "a functional nodegraph's output type differs from its nodedef's";
    /// An `<input>` on a functional nodegraph.
    FunctionalGraphInput = "MTLX-E304", Error, "an <input> on a functional nodegraph has no effect";
    /// A nodegraph with no outputs.
    NoOutputs = "MTLX-W305", Warning, "a nodegraph has no outputs: nothing in it can be evaluated";

    /// A value that does not parse as its type.
    InvalidValue = "MTLX-E401", Error, "a value does not parse as its type";
    /// A type that is neither standard nor declared by a typedef.
    UnknownType = "MTLX-W402", Warning, "a type is neither a standard type nor declared by a typedef";
    /// A value MaterialX reads only in part (text after a number, an empty
    /// list item) or that mtlx reads more strictly than MaterialX.
    SloppyValue = "MTLX-W405", Warning, "a value MaterialX reads only in part, or reads where mtlx does not";
    /// `unittype` names no unittypedef.
    NoSuchUnitType = "MTLX-E403", Error, "unittype names no unittypedef";
    /// `unit` names no unit of its unit type.
    NoSuchUnit = "MTLX-E404", Error, "unit names no unit of the element's unit type";

    /// A `collection` attribute names no collection.
    NoSuchCollection = "MTLX-E501", Error, "collection names no collection";
    /// A collection includes itself.
    CollectionCycle = "MTLX-E502", Error, "a collection's includecollection chain comes back to itself";
    /// A backdrop `contains` names an element that is not there.
    InvalidBackdropContains = "MTLX-E503", Error, "a backdrop's contains names an element that is not in its scope";
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl serde::Serialize for Code {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

/// Where a diagnostic points in the source: a span for rendering, and the
/// 1-based line and column of its start (columns in characters).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file and bytes.
    pub origin: Origin,
    /// 1-based line of the span's start.
    pub line: u32,
    /// 1-based column of the span's start, in characters.
    pub column: u32,
}

impl Location {
    /// The location of `origin` in `doc`'s files.
    pub fn of(doc: &Document, origin: Origin) -> Location {
        let lc = doc.line_col(origin);
        Location { origin, line: lc.line, column: lc.column }
    }

    /// The file.
    pub fn file(self) -> FileId {
        self.origin.file
    }

    /// The path of the file in `doc`.
    pub fn path(self, doc: &Document) -> &Path {
        doc.file(self.origin.file).path()
    }
}

/// The longest message, label message or note a diagnostic keeps, in
/// bytes. Messages quote names and values from the document, and a 50 MB
/// value quoted whole would make a 50 MB message; past this length the
/// middle of the text gives way to a note of how much was cut.
pub const MAX_MESSAGE_LEN: usize = 1024;

/// `text` itself when it is at most `max` bytes long (`max` at least 64);
/// otherwise its start and end around `…(N bytes cut)…`, about `max` bytes
/// in all, cut at character boundaries.
pub fn shorten(text: &str, max: usize) -> std::borrow::Cow<'_, str> {
    if text.len() <= max.max(64) {
        return text.into();
    }
    let max = max.max(64);
    let floor = |mut i: usize| {
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let head = floor(max * 2 / 3);
    let tail = floor(text.len() - max / 4);
    format!("{}…({} bytes cut)…{}", &text[..head], tail - head, &text[tail..]).into()
}

/// `text`, shortened to [`MAX_MESSAGE_LEN`].
fn bounded(text: String) -> String {
    match shorten(&text, MAX_MESSAGE_LEN) {
        std::borrow::Cow::Borrowed(_) => text,
        std::borrow::Cow::Owned(short) => short,
    }
}

/// A secondary place a diagnostic points at.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    /// The element.
    pub element: ElementId,
    /// Where it is, if it was read from a file.
    pub location: Option<Location>,
    /// What it has to do with the diagnostic.
    pub message: String,
}

/// One problem found in a document.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Error or warning (the code's severity).
    pub severity: Severity,
    /// The stable code of the rule.
    pub code: Code,
    /// What is wrong, in a sentence that reads without the source.
    pub message: String,
    /// The element at fault; `None` for the document itself.
    pub element: Option<ElementId>,
    /// The element's name path; `None` for the document itself.
    pub path: Option<String>,
    /// Where the element (or the attribute at fault) is in its source.
    pub location: Option<Location>,
    /// Related places.
    pub labels: Vec<Label>,
    /// Further explanation.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// A diagnostic with code `code` about `element` (the document root for
    /// the document itself), located at the element's start tag.
    pub fn new(doc: &Document, code: Code, element: ElementId, message: impl Into<String>) -> Diagnostic {
        let is_root = element == doc.root();
        Diagnostic {
            severity: code.severity(),
            code,
            message: bounded(message.into()),
            element: (!is_root).then_some(element),
            path: (!is_root).then(|| doc.path(element)),
            location: doc.origin(element).map(|o| Location::of(doc, o)),
            labels: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Points the diagnostic at the value of attribute `attribute` of its
    /// element, when that was read from a file (otherwise it stays at the
    /// element).
    pub fn at_attribute(mut self, doc: &Document, attribute: &str) -> Diagnostic {
        let element = self.element.unwrap_or(doc.root());
        if let Some(origin) = doc.attribute_origin(element, attribute) {
            self.location = Some(Location::of(doc, origin));
        }
        self
    }

    /// Adds a label on `element`.
    pub fn with_label(mut self, doc: &Document, element: ElementId, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            element,
            location: doc.origin(element).map(|o| Location::of(doc, o)),
            message: bounded(message.into()),
        });
        self
    }

    /// Adds a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(bounded(note.into()));
        self
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// The 1-based line, if the element was read from a file.
    pub fn line(&self) -> Option<u32> {
        self.location.map(|l| l.line)
    }

    /// The 1-based column, if the element was read from a file.
    pub fn column(&self) -> Option<u32> {
        self.location.map(|l| l.column)
    }
}

impl fmt::Display for Diagnostic {
    /// `error[MTLX-E101] graph/node/in: message`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}[{}]", self.severity, self.code)?;
        if let Some(path) = &self.path {
            write!(f, " {path}")?;
        }
        write!(f, ": {}", self.message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_match_their_severity() {
        let mut seen = std::collections::HashSet::new();
        for &code in Code::ALL {
            assert!(seen.insert(code.as_str()), "{code} twice");
            assert_eq!(Code::parse(code.as_str()), Some(code));
            let letter = match code.severity() {
                Severity::Error => "MTLX-E",
                Severity::Warning => "MTLX-W",
            };
            assert!(code.as_str().starts_with(letter), "{code}");
            assert_eq!(code.as_str().len(), 9, "{code}");
        }
        assert_eq!(Code::parse("MTLX-E999"), None);
    }

    #[test]
    fn long_texts_keep_their_start_and_end() {
        assert_eq!(shorten("short", 100), "short");
        let long = format!("start {} end", "é".repeat(1000));
        let short = shorten(&long, 200);
        assert!(short.starts_with("start é") && short.ends_with("é end"), "{short}");
        assert!(short.contains("bytes cut)…"), "{short}");
        assert!(short.len() < 240, "{}", short.len());
        let cut: usize = short.split("…(").nth(1).and_then(|s| s.split(' ').next()).unwrap().parse().unwrap();
        assert_eq!(short.len() - "…( bytes cut)…".len() - cut.to_string().len() + cut, long.len());
    }
}
