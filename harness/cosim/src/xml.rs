//! The XML helpers the SSP and OSP readers and writers share: parsing with line numbers
//! found once per document, attribute and element lookups whose errors name the file and
//! the line, and the escaping and number forms every written file uses.

use crate::error::{io, Error, Result};
use std::path::Path;

/// An error about a system file: the file's path, then what is wrong.
pub(crate) fn bad(path: &Path, msg: impl std::fmt::Display) -> Error {
    Error::System(format!("{}: {msg}", path.display()))
}

/// An attribute of `n`, or an error naming the element and its line.
pub(crate) fn attr<'a>(file: &Path, n: roxmltree::Node<'a, '_>, name: &str) -> Result<&'a str> {
    n.attribute(name).ok_or_else(|| {
        bad(file, format!("line {}: <{}> has no {name} attribute", line(n), n.tag_name().name()))
    })
}

thread_local! {
    /// For [`line`]: the address and length of the text last asked about and the offsets
    /// where its lines start; emptied by [`parse_xml`] for every new document, so that a
    /// new text at a freed one's address is never read with the old offsets.
    static LINE_STARTS: std::cell::RefCell<(usize, usize, Vec<usize>)> = const { std::cell::RefCell::new((0, 0, Vec::new())) };
}

/// Parses an XML text (and forgets the line starts of the document before).
pub(crate) fn parse_xml(
    text: &str,
) -> std::result::Result<roxmltree::Document<'_>, roxmltree::Error> {
    LINE_STARTS.with(|c| c.borrow_mut().2.clear());
    roxmltree::Document::parse(text)
}

/// The 1-based line of a node. roxmltree counts lines from the start of the text on
/// every call, which made reading quadratic in a file's size (every connection keeps its
/// line); the offsets of the line starts are found once per document instead and
/// searched.
pub(crate) fn line(n: roxmltree::Node) -> u32 {
    let text = n.document().input_text();
    let pos = n.range().start;
    LINE_STARTS.with(|c| {
        let mut c = c.borrow_mut();
        let key = (text.as_ptr() as usize, text.len());
        if (c.0, c.1) != key || c.2.is_empty() {
            let starts = std::iter::once(0)
                .chain(text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i + 1))
                .collect();
            *c = (key.0, key.1, starts);
        }
        c.2.partition_point(|&s| s <= pos) as u32
    })
}

pub(crate) fn number(file: &Path, n: roxmltree::Node, name: &str) -> Result<f64> {
    let s = attr(file, n, name)?;
    s.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
        bad(file, format!("line {}: {name} = \"{s}\" is not a finite number", line(n)))
    })
}

pub(crate) fn is(n: roxmltree::Node, ns: &str, name: &str) -> bool {
    n.is_element() && n.tag_name().name() == name && n.tag_name().namespace() == Some(ns)
}

/// The element children of `n`.
pub(crate) fn elements<'a, 'i>(
    n: roxmltree::Node<'a, 'i>,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    n.children().filter(|c| c.is_element())
}

/// An element rampsim does not support: an error naming it and its line.
pub(crate) fn unsupported(file: &Path, n: roxmltree::Node, why: &str) -> Error {
    bad(file, format!("line {}: <{}> is not supported: {why}", line(n), n.tag_name().name()))
}

/// Escapes text for an XML attribute: the model-description writer's escape, so that
/// every XML file the project writes escapes alike.
pub use fmi_import::md::escape as esc;

/// A number in the shortest form that reads back exactly.
pub fn num(x: f64) -> String {
    zmij::Buffer::new().format(x).to_string()
}

/// The text of the XML file `path` (a `what`, for messages), read within the size limit of
/// a model description.
pub(crate) fn read_file(path: &Path, what: &str) -> Result<String> {
    fmi_import::archive::read_text(path, fmi_import::archive::MAX_DESCRIPTION, what)
        .map_err(io(format!("reading {}", path.display())))
}

/// `text`, read from `path`, parsed; an error names the file.
pub(crate) fn parse_file<'t>(path: &Path, text: &'t str) -> Result<roxmltree::Document<'t>> {
    parse_xml(text).map_err(|e| bad(path, format!("not well-formed XML: {e}")))
}
