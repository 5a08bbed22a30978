//! A small XML element writer for the robot exports (MJCF, URDF): one element per line, two
//! spaces per level, attributes in the order given and escaped.

use std::fmt::Display;
use std::fmt::Write as _;

/// An XML document being written.
#[derive(Debug, Default)]
pub(crate) struct Xml {
    text: String,
    depth: usize,
}

/// An element's attributes: name and value, in order.
pub(crate) type Attrs<'a> = &'a [(&'a str, &'a dyn Display)];

impl Xml {
    /// A line written as it is at the current depth (a prolog, a comment).
    pub fn raw(&mut self, line: &str) {
        self.indent();
        self.text.push_str(line);
        self.text.push('\n');
    }

    /// `<tag …>`, with what follows one level deeper until [`Xml::close`].
    pub fn open(&mut self, tag: &str, attrs: Attrs<'_>) {
        self.start(tag, attrs);
        self.text.push_str(">\n");
        self.depth += 1;
    }

    /// `<tag …/>`.
    pub fn empty(&mut self, tag: &str, attrs: Attrs<'_>) {
        self.start(tag, attrs);
        self.text.push_str("/>\n");
    }

    /// `</tag>`, one level up.
    pub fn close(&mut self, tag: &str) {
        self.depth = self.depth.saturating_sub(1);
        self.indent();
        let _ = writeln!(self.text, "</{tag}>");
    }

    /// The document.
    pub fn finish(self) -> String {
        self.text
    }

    fn start(&mut self, tag: &str, attrs: Attrs<'_>) {
        self.indent();
        self.text.push('<');
        self.text.push_str(tag);
        for (name, value) in attrs {
            let _ = write!(self.text, " {name}=\"{}\"", escape(&value.to_string()));
        }
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.text.push_str("  ");
        }
    }
}

/// An attribute value with `&`, `<`, `>` and `"` escaped.
fn escape(value: &str) -> std::borrow::Cow<'_, str> {
    if !value.contains(['&', '<', '>', '"']) {
        return value.into();
    }
    value
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .into()
}

#[cfg(test)]
mod tests {
    use super::Xml;

    #[test]
    fn elements_nest_by_two_spaces_and_values_are_escaped() {
        let mut x = Xml::default();
        x.open("a", &[("n", &1)]);
        x.empty("b", &[("t", &"x<\"&>")]);
        x.close("a");
        assert_eq!(
            x.finish(),
            "<a n=\"1\">\n  <b t=\"x&lt;&quot;&amp;&gt;\"/>\n</a>\n"
        );
    }
}
