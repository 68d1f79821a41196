//! Where the cursor is in the text being typed, read from the text itself:
//! while a user types, the buffer is mostly not well-formed, so the model
//! cannot say. A light scan from the start to the cursor keeps the stack
//! of open elements (by category and name, so that the last good model
//! can find them by path) and the state of the tag the cursor is in.

/// An element open at the cursor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Open {
    /// Its tag.
    pub category: String,
    /// Its `name`, if written.
    pub name: Option<String>,
    /// Its `type`, if written.
    pub type_name: Option<String>,
}

/// What the cursor is in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum At {
    /// Text between tags.
    Content,
    /// A tag name being typed after `<`; `start` is the byte after the `<`.
    TagName {
        /// What has been typed.
        partial: String,
        /// Where it starts.
        start: usize,
    },
    /// Between attributes of a start tag.
    AttributeName {
        /// The tag.
        tag: String,
        /// The attributes written so far.
        attrs: Vec<(String, String)>,
    },
    /// An attribute value.
    Value {
        /// The tag.
        tag: String,
        /// The other attributes written so far.
        attrs: Vec<(String, String)>,
        /// The attribute.
        attribute: String,
        /// What has been typed of the value.
        partial: String,
        /// Where the value starts.
        start: usize,
    },
}

/// The cursor's context: the open elements, outermost first (the
/// `<materialx>` element included), and what it is in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CursorContext {
    /// The open elements.
    pub parents: Vec<Open>,
    /// What the cursor is in.
    pub at: At,
}

impl CursorContext {
    /// The name path of the innermost open element (below `<materialx>`),
    /// or `None` when one of them has no name written.
    pub fn parent_path(&self) -> Option<String> {
        let names: Option<Vec<&str>> = self.parents.iter().skip(1).map(|o| o.name.as_deref()).collect();
        Some(names?.join("/"))
    }

    /// The value of an attribute of the tag the cursor is in.
    pub fn attr(&self, name: &str) -> Option<&str> {
        let attrs = match &self.at {
            At::AttributeName { attrs, .. } | At::Value { attrs, .. } => attrs,
            _ => return None,
        };
        attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }
}

enum State {
    Content,
    TagName { start: usize },
    Attrs { tag: String, attrs: Vec<(String, String)>, key: Option<String> },
    Value { tag: String, attrs: Vec<(String, String)>, key: String, quote: u8, start: usize },
}

/// The context of byte `cursor` of `text`.
pub fn context_at(text: &str, cursor: usize) -> CursorContext {
    let mut cursor = cursor.min(text.len());
    while !text.is_char_boundary(cursor) {
        cursor -= 1;
    }
    let bytes = &text.as_bytes()[..cursor];
    let mut parents: Vec<Open> = Vec::new();
    let mut state = State::Content;
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        state = match state {
            State::Content => {
                if b != b'<' {
                    i += 1;
                    State::Content
                } else if let Some(skip) = skip_special(bytes, i) {
                    i = skip;
                    State::Content
                } else if bytes.get(i + 1) == Some(&b'/') {
                    let end = bytes[i..].iter().position(|&c| c == b'>').map_or(bytes.len(), |p| i + p + 1);
                    let name =
                        String::from_utf8_lossy(&bytes[i + 2..end.saturating_sub(1).max(i + 2)]).trim().to_owned();
                    if let Some(at) = parents.iter().rposition(|o| o.category == name) {
                        parents.truncate(at);
                    }
                    i = end;
                    State::Content
                } else {
                    i += 1;
                    State::TagName { start: i }
                }
            }
            State::TagName { start } => {
                if b.is_ascii_whitespace() || b == b'>' || b == b'/' {
                    let tag = String::from_utf8_lossy(&bytes[start..i]).into_owned();
                    State::Attrs { tag, attrs: Vec::new(), key: None }
                } else {
                    i += 1;
                    State::TagName { start }
                }
            }
            State::Attrs { tag, attrs, key } => {
                if b == b'>' {
                    let self_closing = i > 0 && bytes[i - 1] == b'/';
                    if !self_closing {
                        let find = |key: &str| attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
                        let (name, type_name) = (find("name"), find("type"));
                        parents.push(Open { category: tag, name, type_name });
                    }
                    i += 1;
                    State::Content
                } else if b == b'"' || b == b'\'' {
                    i += 1;
                    State::Value { tag, attrs, key: key.unwrap_or_default(), quote: b, start: i }
                } else if b.is_ascii_alphanumeric() || b == b'_' || b == b':' || b == b'-' {
                    let end = bytes[i..]
                        .iter()
                        .position(|&c| !(c.is_ascii_alphanumeric() || c == b'_' || c == b':' || c == b'-'))
                        .map_or(bytes.len(), |p| i + p);
                    let word = String::from_utf8_lossy(&bytes[i..end]).into_owned();
                    i = end;
                    State::Attrs { tag, attrs, key: Some(word) }
                } else {
                    i += 1;
                    State::Attrs { tag, attrs, key }
                }
            }
            State::Value { tag, mut attrs, key, quote, start } => {
                if b == quote {
                    attrs.push((key, String::from_utf8_lossy(&bytes[start..i]).into_owned()));
                    i += 1;
                    State::Attrs { tag, attrs, key: None }
                } else {
                    i += 1;
                    State::Value { tag, attrs, key, quote, start }
                }
            }
        };
    }
    let at = match state {
        State::Content => At::Content,
        State::TagName { start } => At::TagName { partial: text[start..cursor].to_owned(), start },
        State::Attrs { tag, attrs, .. } => At::AttributeName { tag, attrs },
        State::Value { tag, attrs, key, start, .. } => {
            At::Value { tag, attrs, attribute: key, partial: text[start..cursor].to_owned(), start }
        }
    };
    CursorContext { parents, at }
}

/// Past a comment, processing instruction, CDATA section or declaration
/// starting at `i` (the end of the text if it does not close).
fn skip_special(bytes: &[u8], i: usize) -> Option<usize> {
    let rest = &bytes[i..];
    let close: &[u8] = if rest.starts_with(b"<!--") {
        b"-->"
    } else if rest.starts_with(b"<![CDATA[") {
        b"]]>"
    } else if rest.starts_with(b"<?") {
        b"?>"
    } else if rest.starts_with(b"<!") {
        b">"
    } else {
        return None;
    };
    let from = i + 2;
    Some(bytes[from..].windows(close.len()).position(|w| w == close).map_or(bytes.len(), |p| from + p + close.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_open_elements_and_the_value_being_typed() {
        let text = "<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <!-- <nodegraph name=\"no\"> -->\n  \
                    <nodegraph name=\"g\">\n    <add name=\"a\" type=\"float\" />\n    <mix name=\"m\" type=\"float\">\n      \
                    <input name=\"fg\" type=\"float\" nodename=\"a";
        let cx = context_at(text, text.len());
        assert_eq!(cx.parent_path().as_deref(), Some("g/m"));
        match &cx.at {
            At::Value { tag, attribute, partial, .. } => {
                assert_eq!((tag.as_str(), attribute.as_str(), partial.as_str()), ("input", "nodename", "a"));
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(cx.attr("type"), Some("float"));

        let closed = format!("{text}\" />\n    </mix>\n    <");
        let cx = context_at(&closed, closed.len());
        assert_eq!(cx.parent_path().as_deref(), Some("g"));
        assert_eq!(cx.at, At::TagName { partial: String::new(), start: closed.len() });
    }
}
