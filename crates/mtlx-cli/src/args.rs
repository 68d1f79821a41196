//! Command-line arguments, as clap parses them.

use clap::{ArgGroup, Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Read, check, walk, edit and draw MaterialX documents.
#[derive(Parser, Debug)]
#[command(name = "mtlx", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// Options every subcommand that reads documents takes.
#[derive(Args, Debug, Clone, Default)]
pub struct ReadArgs {
    /// A data-library folder laid out like MaterialX's `libraries/`
    /// (repeatable). Given, it replaces the default libraries.
    #[arg(long = "library", value_name = "DIR", global = true)]
    pub library: Vec<PathBuf>,
    /// Keep a document older than 1.39 as written instead of upgrading it.
    #[arg(long, global = true)]
    pub no_upgrade: bool,
    /// Folders searched for `xi:include` files not found beside the document.
    #[arg(long = "search-path", value_name = "DIR", global = true)]
    pub search_path: Vec<PathBuf>,
    /// Allow includes to read any file, not only those inside the document's
    /// folder, a search-path folder or a library folder.
    #[arg(long, global = true)]
    pub allow_outside_includes: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TextOrJson {
    #[default]
    Text,
    Json,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check documents against the rules of MaterialX and of graph handling.
    ///
    /// Text output goes to standard error: each diagnostic with the part of
    /// its source line around the column (cut with an ellipsis where the line
    /// is long), at most --max-diagnostics per file, then a line counting the
    /// rest by code. JSON goes to standard output and lists every diagnostic
    /// of every file, each file as soon as it is checked. Exit status: 0 when
    /// every file is ok, 1 when one is not, 2 when one cannot be read.
    Validate(ValidateArgs),
    /// Write a document back as MaterialX writes it.
    Fmt(FmtArgs),
    /// Summarise a document: version, counts, materials, nodegraphs, definitions.
    Info(InfoArgs),
    /// The shader-generation graph of a material, shader node or output.
    Shadergraph(ShadergraphArgs),
    /// Walk a graph upstream (what feeds an element) or downstream (what it feeds).
    Traverse(TraverseArgs),
    /// Draw the graph upstream of a root, or of every root: Mermaid, DOT, SVG, HTML or JSON.
    Graph(GraphArgs),
    /// Flatten node instances into their nodegraphs, or nodegraphs into their parent scope.
    Flatten(FlattenArgs),
    /// Move sibling nodes into a new compound nodegraph.
    Group(GroupArgs),
    /// Publish a compound nodegraph as a new definition (nodedef + functional nodegraph).
    Publish(PublishArgs),
    /// Give every node every input of its definition, or (--minimize) drop the defaults.
    Complete(CompleteArgs),
    /// Publish, unpublish or rename a compound nodegraph's interface ports.
    Interface(InterfaceArgs),
    /// Serve the Language Server Protocol over standard input and output.
    Lsp(LspArgs),
}

#[derive(Args, Debug)]
pub struct LspArgs {
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
pub struct ShadergraphArgs {
    /// The document.
    pub file: PathBuf,
    /// The path of the material node, shader node or output.
    #[arg(long, value_name = "PATH", required_unless_present = "all")]
    pub element: Option<String>,
    /// Every renderable element instead (as MaterialX's
    /// findRenderableElements finds them); JSON is then a list.
    #[arg(long, conflicts_with = "element")]
    pub all: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: TextOrJson,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: TextOrJson,
    /// Treat warnings as failures.
    #[arg(long)]
    pub strict: bool,
    /// In text output, show at most N diagnostics per file, then one line
    /// counting the rest by code (0: show all). JSON holds every one.
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub max_diagnostics: usize,
    /// Documents to check.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
pub struct FmtArgs {
    /// The document (with `--check`, any number of documents).
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Write the content of each xi:include in its place.
    #[arg(long)]
    pub inline_includes: bool,
    /// Write nothing; list the files whose text would change (exit 1 if any).
    #[arg(long)]
    pub check: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The document.
    pub file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: TextOrJson,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
#[command(group(ArgGroup::new("start").required(true).args(["upstream", "downstream", "all_roots", "all_nodes"])))]
pub struct TraverseArgs {
    /// The document.
    pub file: PathBuf,
    /// The output or node to walk upstream from: MaterialX's traverseGraph edges.
    #[arg(long, value_name = "PATH")]
    pub upstream: Option<String>,
    /// The node or nodegraph to walk downstream from: the ports it feeds, and
    /// the edges from there on.
    #[arg(long, value_name = "PATH")]
    pub downstream: Option<String>,
    /// Walk upstream from every root (document outputs, compound nodegraph
    /// outputs, materials); JSON: an array of upstream results.
    #[arg(long)]
    pub all_roots: bool,
    /// Walk downstream from every node; JSON: an array of downstream results.
    #[arg(long)]
    pub all_nodes: bool,
    /// Upstream, descend into the functional nodegraphs that implement nodes.
    #[arg(long)]
    pub into_definitions: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: TextOrJson,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
pub struct FlattenArgs {
    /// The document.
    pub file: PathBuf,
    /// Flatten only this node instance (a path; repeatable).
    #[arg(long = "node", value_name = "PATH")]
    pub nodes: Vec<String>,
    /// Dissolve this compound nodegraph into its parent scope (a name or path; repeatable).
    #[arg(long = "nodegraph", value_name = "NAME")]
    pub nodegraphs: Vec<String>,
    /// Dissolve every compound nodegraph.
    #[arg(long)]
    pub all_nodegraphs: bool,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GraphFormat {
    #[default]
    Mermaid,
    Dot,
    Svg,
    Html,
    Json,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GraphDirection {
    #[default]
    #[value(name = "TD")]
    Td,
    #[value(name = "LR")]
    Lr,
    #[value(name = "BT")]
    Bt,
    #[value(name = "RL")]
    Rl,
}

#[derive(Args, Debug)]
pub struct GraphArgs {
    /// The document.
    pub file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: GraphFormat,
    /// The output or node to draw upstream of (default: every root).
    #[arg(long, value_name = "PATH")]
    pub root: Option<String>,
    /// Which way the graph flows.
    #[arg(long, value_enum, default_value_t, ignore_case = true)]
    pub direction: GraphDirection,
    /// Show the values of unconnected inputs.
    #[arg(long)]
    pub values: bool,
    /// Descend into the functional nodegraphs that implement nodes.
    #[arg(long)]
    pub into_definitions: bool,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
pub struct GroupArgs {
    /// The document.
    pub file: PathBuf,
    /// The nodes to group: paths of siblings, comma-separated.
    #[arg(long, value_name = "PATH,PATH,...", value_delimiter = ',', required = true)]
    pub nodes: Vec<String>,
    /// The new nodegraph's name.
    #[arg(long, value_name = "NAME")]
    pub name: String,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
pub struct PublishArgs {
    /// The document.
    pub file: PathBuf,
    /// The compound nodegraph to publish (a name or path).
    #[arg(long, value_name = "NAME")]
    pub nodegraph: String,
    /// The node category the definition declares.
    #[arg(long = "node", value_name = "CATEGORY")]
    pub category: String,
    /// The nodedef's name (default: ND_ and the category).
    #[arg(long, value_name = "ND")]
    pub nodedef: Option<String>,
    /// The nodedef's nodegroup.
    #[arg(long, value_name = "G")]
    pub nodegroup: Option<String>,
    /// The nodedef's version.
    #[arg(long, value_name = "V")]
    pub version: Option<String>,
    /// The nodedef's doc string.
    #[arg(long = "doc", value_name = "TEXT")]
    pub doc: Option<String>,
    /// Replace the nodegraph by an instance of the new node.
    #[arg(long)]
    pub replace: bool,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
pub struct CompleteArgs {
    /// The document.
    pub file: PathBuf,
    /// Drop each unconnected input whose value is its definition's default instead.
    #[arg(long, visible_alias = "minimise")]
    pub minimize: bool,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Args, Debug)]
#[command(group(ArgGroup::new("edit").required(true).args(["publish", "unpublish", "rename"])))]
pub struct InterfaceArgs {
    /// The document.
    pub file: PathBuf,
    /// Publish this inner input (GRAPH/NODE/INPUT) on its nodegraph's interface.
    #[arg(long, value_name = "INPUT_PATH")]
    pub publish: Option<String>,
    /// With --publish: the interface input's name (default: the input's).
    #[arg(long = "as", value_name = "NAME", requires = "publish")]
    pub as_name: Option<String>,
    /// Remove this interface input (GRAPH/INPUT), giving its value back to the inputs bound to it.
    #[arg(long, value_name = "GRAPH/INPUT")]
    pub unpublish: Option<String>,
    /// Rename this interface port (GRAPH/PORT) and every reference to it.
    #[arg(long, value_name = "GRAPH/PORT", requires = "to")]
    pub rename: Option<String>,
    /// With --rename: the new name.
    #[arg(long, value_name = "NEW", requires = "rename")]
    pub to: Option<String>,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

pub fn parse() -> Cli {
    Cli::parse()
}
