//! What kind of element an element is: MaterialX's class registry.

/// The class of an element, as MaterialX's element registry assigns it from the
/// tag (`Element.cpp`, `INSTANTIATE_CONCRETE_SUBCLASS`).
///
/// An unregistered tag inside a graph element (the document or a nodegraph)
/// is a [`Node`](ElementKind::Node) of that category; anywhere else it is
/// [`Generic`](ElementKind::Generic). The tag itself is always kept as the
/// element's category. The last four kinds are not MaterialX elements: they
/// keep comments, blank lines, text and `xi:include` directives in the tree so
/// that a document is written back as it was read.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
#[non_exhaustive]
pub enum ElementKind {
    /// `<materialx>`: the document itself (only ever the root).
    Document,
    /// A node of any category (`<image>`, `<standard_surface>`, ...).
    Node,
    /// `<nodegraph>`.
    NodeGraph,
    /// `<input>`.
    Input,
    /// `<output>`.
    Output,
    /// `<token>`.
    Token,
    /// `<nodedef>`.
    NodeDef,
    /// `<implementation>`.
    Implementation,
    /// `<typedef>`.
    TypeDef,
    /// `<member>` of a typedef.
    Member,
    /// `<unittypedef>`.
    UnitTypeDef,
    /// `<unitdef>`.
    UnitDef,
    /// `<unit>` of a unitdef.
    Unit,
    /// `<targetdef>`.
    TargetDef,
    /// `<attributedef>`.
    AttributeDef,
    /// `<geompropdef>`.
    GeomPropDef,
    /// `<geominfo>`.
    GeomInfo,
    /// `<geomprop>` of a geominfo.
    GeomProp,
    /// `<collection>`.
    Collection,
    /// `<look>`.
    Look,
    /// `<lookgroup>`.
    LookGroup,
    /// `<materialassign>`.
    MaterialAssign,
    /// `<propertyassign>`.
    PropertyAssign,
    /// `<propertysetassign>`.
    PropertySetAssign,
    /// `<variantassign>`.
    VariantAssign,
    /// `<visibility>`.
    Visibility,
    /// `<propertyset>`.
    PropertySet,
    /// `<property>`.
    Property,
    /// `<variantset>`.
    VariantSet,
    /// `<variant>`.
    Variant,
    /// `<backdrop>`.
    Backdrop,
    /// Any other tag outside a graph element (MaterialX's GenericElement).
    Generic,
    /// `<!-- ... -->`.
    Comment,
    /// A blank line between elements (MaterialX's `newline` element).
    Newline,
    /// Character data inside an element (MaterialX drops it; it is kept here).
    Text,
    /// An `<xi:include href=...>` directive, kept where it was written.
    Include,
}

impl ElementKind {
    /// The kind MaterialX gives the tag `category` under a parent of kind `parent`.
    pub fn classify(category: &str, parent: ElementKind) -> ElementKind {
        use ElementKind::*;
        match category {
            "nodegraph" => NodeGraph,
            "input" => Input,
            "output" => Output,
            "token" => Token,
            "nodedef" => NodeDef,
            "implementation" => Implementation,
            "typedef" => TypeDef,
            "member" => Member,
            "unittypedef" => UnitTypeDef,
            "unitdef" => UnitDef,
            "unit" => Unit,
            "targetdef" => TargetDef,
            "attributedef" => AttributeDef,
            "geompropdef" => GeomPropDef,
            "geominfo" => GeomInfo,
            "geomprop" => GeomProp,
            "collection" => Collection,
            "look" => Look,
            "lookgroup" => LookGroup,
            "materialassign" => MaterialAssign,
            "propertyassign" => PropertyAssign,
            "propertysetassign" => PropertySetAssign,
            "variantassign" => VariantAssign,
            "visibility" => Visibility,
            "propertyset" => PropertySet,
            "property" => Property,
            "variantset" => VariantSet,
            "variant" => Variant,
            "backdrop" => Backdrop,
            _ if parent.is_graph() => Node,
            _ => Generic,
        }
    }

    /// A graph element: a container of nodes (the document or a nodegraph).
    pub fn is_graph(self) -> bool {
        matches!(self, ElementKind::Document | ElementKind::NodeGraph)
    }

    /// Not a MaterialX element: a comment, blank line, text or include directive.
    pub fn is_trivia(self) -> bool {
        matches!(self, ElementKind::Comment | ElementKind::Newline | ElementKind::Text | ElementKind::Include)
    }

    /// A port: an input or an output.
    pub fn is_port(self) -> bool {
        matches!(self, ElementKind::Input | ElementKind::Output)
    }

    /// An element that holds a typed value (MaterialX's ValueElement).
    pub fn is_value_element(self) -> bool {
        matches!(
            self,
            ElementKind::Input
                | ElementKind::Output
                | ElementKind::Token
                | ElementKind::Member
                | ElementKind::AttributeDef
                | ElementKind::GeomProp
                | ElementKind::Property
        )
    }

    /// An element with inputs, outputs and tokens (MaterialX's InterfaceElement).
    pub fn is_interface(self) -> bool {
        matches!(
            self,
            ElementKind::Node
                | ElementKind::NodeGraph
                | ElementKind::NodeDef
                | ElementKind::Implementation
                | ElementKind::Variant
        )
    }
}
