//! Reading and writing `.mtlx` XML, and bringing old documents up to date.

pub(crate) mod escape;
mod include;
mod parallel;
pub(crate) mod read;
mod replace;
mod scan;
pub(crate) mod upgrade;
mod write;

pub use read::{ReadError, ReadOptions, read_bytes, read_file, read_str};
pub use replace::replace_file;
pub use write::{WriteOptions, write_file, write_string, write_to};
