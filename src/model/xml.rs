//! A small XML reader that keeps the file, line and column of every element.
//!
//! JSBSim files use plain XML: elements, attributes, text, comments,
//! processing instructions, a DOCTYPE now and then, and the five predefined
//! entities plus character references. That is all this reader accepts; it
//! never panics, and every error it returns is located.

use crate::error::{Location, ModelError};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Default cap on the bytes one model may read, all its files together, plus the
/// text produced by expanding `<!ENTITY>` references: 64 MiB. The largest file of
/// JSBSim 1.3.3's aircraft, engine and system directories is under 1 MB, so this is
/// far above any real model and far below what would exhaust memory. Raised with
/// `--max-model-bytes`.
pub const DEFAULT_MAX_MODEL_BYTES: u64 = 64 << 20;

/// Cap on the number of files one model may read (the aircraft file and every
/// `file=` include, counted each time it is met): 1000. A JSBSim aircraft reads a
/// few dozen; a file that includes the next one ten times, eight deep, would read
/// 10⁸.
pub const MAX_MODEL_FILES: usize = 1000;

/// Cap on the elements of one model, all files together: 250 000. The largest
/// JSBSim 1.3.3 aircraft file (f22.xml) has about 1 300; an element costs at most
/// about 1 kB in memory (its capped path included), so this bounds the tree at a
/// few hundred MB whatever the file.
pub const MAX_MODEL_ELEMENTS: usize = 250_000;
/// Longest element or attribute name, bytes.
pub const MAX_NAME_BYTES: usize = 1000;
/// Most attributes on one element (JSBSim's have at most a handful).
pub const MAX_ATTRIBUTES: usize = 1000;
/// Longest element path kept for messages, bytes; a deeper path keeps its end,
/// after an ellipsis, so that deep nesting cannot multiply memory.
pub const MAX_PATH_BYTES: usize = 512;

/// What one model (or one other input file) may still read: bytes and files.
#[derive(Debug, Clone)]
pub struct Budget {
    /// Bytes that may be read or produced by entity expansion, in total.
    pub max_bytes: u64,
    /// Bytes used so far.
    pub used_bytes: u64,
    /// Files that may be read, in total.
    pub max_files: usize,
    /// Files read so far.
    pub files: usize,
    /// Elements that may be read, in total.
    pub max_elements: usize,
    /// Elements read so far.
    pub elements: usize,
}

impl Default for Budget {
    fn default() -> Self {
        Budget::new(DEFAULT_MAX_MODEL_BYTES)
    }
}

impl Budget {
    /// A budget of `max_bytes` bytes and [`MAX_MODEL_FILES`] files.
    pub fn new(max_bytes: u64) -> Self {
        Budget {
            max_bytes,
            used_bytes: 0,
            max_files: MAX_MODEL_FILES,
            files: 0,
            max_elements: MAX_MODEL_ELEMENTS,
            elements: 0,
        }
    }
    fn left(&self) -> u64 {
        self.max_bytes.saturating_sub(self.used_bytes)
    }
}

fn file_error(path: &Path, msg: impl Into<String>, hint: Option<String>) -> ModelError {
    ModelError {
        location: Location {
            file: path.to_path_buf(),
            line: 0,
            column: 0,
            element: String::new(),
        },
        message: msg.into(),
        hint,
    }
}

/// Read a whole input file within a byte limit: only a regular file (a FIFO or a
/// device such as `/dev/zero` is refused before it is opened, so nothing blocks),
/// its size checked from the metadata before reading, and the read itself stopped
/// at the limit in case the file grows meanwhile. `hint` says what to do about
/// a file over the limit.
pub fn read_bounded(path: &Path, max_bytes: u64, hint: &str) -> Result<Vec<u8>, ModelError> {
    let too_big = |len: u64| {
        file_error(
            path,
            format!("file is {len} bytes, over the limit of {max_bytes} bytes"),
            Some(hint.to_string()),
        )
    };
    let meta = std::fs::metadata(path)
        .map_err(|e| file_error(path, format!("cannot read file: {e}"), None))?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a pipe, socket or device)"
        };
        return Err(file_error(
            path,
            format!("cannot read file: it is {kind}"),
            Some("give the path of an ordinary file".into()),
        ));
    }
    if meta.len() > max_bytes {
        return Err(too_big(meta.len()));
    }
    let f = std::fs::File::open(path)
        .map_err(|e| file_error(path, format!("cannot read file: {e}"), None))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    f.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| file_error(path, format!("cannot read file: {e}"), None))?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// One XML element with its position in its source file.
#[derive(Debug, Clone)]
pub struct Node {
    /// Element name.
    pub name: String,
    /// Attributes in file order.
    pub attrs: Vec<(String, String)>,
    /// Child elements in file order.
    pub children: Vec<Node>,
    /// The concatenated character data directly inside the element.
    pub text: String,
    /// The file this element came from.
    pub file: Arc<PathBuf>,
    /// 1-based line of the `<`.
    pub line: usize,
    /// 1-based column of the `<`.
    pub column: usize,
    /// Element path from the root of its file, for messages.
    pub path: String,
}

impl Node {
    /// The value of an attribute.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
    /// The first child with this name.
    pub fn child(&self, name: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.name == name)
    }
    /// All children with this name.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
    /// Where this element is.
    pub fn location(&self) -> Location {
        Location {
            file: (*self.file).clone(),
            line: self.line,
            column: self.column,
            element: self.path.clone(),
        }
    }
    /// A located error at this element.
    pub fn error(&self, message: impl Into<String>) -> ModelError {
        ModelError {
            location: self.location(),
            message: message.into(),
            hint: None,
        }
    }
    /// A located error with a hint.
    pub fn error_hint(&self, message: impl Into<String>, hint: impl Into<String>) -> ModelError {
        ModelError {
            location: self.location(),
            message: message.into(),
            hint: Some(hint.into()),
        }
    }
    /// The text, trimmed.
    pub fn trimmed(&self) -> &str {
        self.text.trim()
    }
    /// The non-empty trimmed lines of the text.
    pub fn data_lines(&self) -> impl Iterator<Item = &str> {
        self.text.lines().map(str::trim).filter(|l| !l.is_empty())
    }
}

/// `parent/name`, kept to [`MAX_PATH_BYTES`] by eliding the start of the parent.
fn join_path(parent: &str, name: &str) -> String {
    if parent.is_empty() {
        return name.to_string();
    }
    if parent.len() + 1 + name.len() <= MAX_PATH_BYTES {
        return format!("{parent}/{name}");
    }
    let keep = MAX_PATH_BYTES
        .saturating_sub(name.len() + 4)
        .min(parent.len());
    let mut start = parent.len() - keep;
    while !parent.is_char_boundary(start) {
        start += 1;
    }
    format!("…{}/{name}", &parent[start..])
}

struct Parser<'a> {
    src: &'a [u8],
    pos: usize,
    line: usize,
    col: usize,
    file: Arc<PathBuf>,
    /// Entities declared in the DOCTYPE's internal subset.
    entities: Vec<(String, String)>,
    /// Bytes entity expansion may still produce.
    expansion_left: u64,
    /// The whole budget, for the message.
    expansion_max: u64,
    /// Elements this parse may still create.
    elements_left: usize,
    /// The whole element budget, for the message.
    elements_max: usize,
}

fn err_at(
    file: &Arc<PathBuf>,
    line: usize,
    column: usize,
    element: &str,
    msg: impl Into<String>,
) -> ModelError {
    ModelError {
        location: Location {
            file: (**file).clone(),
            line,
            column,
            element: element.to_string(),
        },
        message: msg.into(),
        hint: None,
    }
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Option<u8> {
        self.src.get(self.pos).copied()
    }
    fn starts_with(&self, s: &str) -> bool {
        self.src
            .get(self.pos..)
            .is_some_and(|r| r.starts_with(s.as_bytes()))
    }
    fn bump(&mut self) -> Option<u8> {
        let c = self.peek()?;
        self.pos += 1;
        if c == b'\n' {
            self.line += 1;
            self.col = 1;
        } else if (c & 0xC0) != 0x80 {
            // count characters, not UTF-8 continuation bytes
            self.col += 1;
        }
        Some(c)
    }
    fn advance(&mut self, n: usize) {
        for _ in 0..n {
            if self.bump().is_none() {
                break;
            }
        }
    }
    fn error(&self, element: &str, msg: impl Into<String>) -> ModelError {
        err_at(&self.file, self.line, self.col, element, msg)
    }
    /// Skip until after `end`; error if the file ends first.
    fn skip_past(&mut self, end: &str, what: &str, element: &str) -> Result<(), ModelError> {
        let (l, c) = (self.line, self.col);
        while !self.starts_with(end) {
            if self.bump().is_none() {
                return Err(err_at(
                    &self.file,
                    l,
                    c,
                    element,
                    format!("unterminated {what}"),
                ));
            }
        }
        self.advance(end.len());
        Ok(())
    }
    fn skip_ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\r' | b'\n')) {
            self.bump();
        }
    }
    fn name(&mut self, element: &str) -> Result<String, ModelError> {
        let start = self.pos;
        while let Some(c) = self.peek() {
            if c.is_ascii_alphanumeric() || matches!(c, b'_' | b'-' | b'.' | b':') || c >= 0x80 {
                self.bump();
            } else {
                break;
            }
        }
        if self.pos == start {
            return Err(self.error(element, "expected a name"));
        }
        if self.pos - start > MAX_NAME_BYTES {
            return Err(self.error(
                element,
                format!("a name longer than {MAX_NAME_BYTES} bytes"),
            ));
        }
        Ok(String::from_utf8_lossy(&self.src[start..self.pos]).into_owned())
    }
    /// Skip the prolog and miscellaneous items until the next element start.
    /// Returns false at the end of the input.
    fn skip_misc(&mut self, element: &str) -> Result<bool, ModelError> {
        loop {
            self.skip_ws();
            if self.peek().is_none() {
                return Ok(false);
            }
            if self.starts_with("<?") {
                self.skip_past("?>", "processing instruction", element)?;
            } else if self.starts_with("<!--") {
                self.skip_past("-->", "comment", element)?;
            } else if self.starts_with("<!DOCTYPE") {
                self.doctype(element)?;
            } else if self.starts_with("<!") {
                self.skip_past(">", "declaration", element)?;
            } else if self.peek() == Some(b'<') {
                return Ok(true);
            } else {
                return Err(self.error(element, "text outside the root element"));
            }
        }
    }
    /// `<!DOCTYPE name [ <!ENTITY a "v"> ... ]>`: keep the general entities.
    fn doctype(&mut self, element: &str) -> Result<(), ModelError> {
        let (l, c) = (self.line, self.col);
        self.advance(9);
        loop {
            match self.peek() {
                None => return Err(err_at(&self.file, l, c, element, "unterminated DOCTYPE")),
                Some(b'>') => {
                    self.bump();
                    return Ok(());
                }
                Some(b'[') => {
                    self.bump();
                    loop {
                        self.skip_ws();
                        if self.peek() == Some(b']') {
                            self.bump();
                            break;
                        } else if self.starts_with("<!--") {
                            self.skip_past("-->", "comment", element)?;
                        } else if self.starts_with("<!ENTITY") {
                            self.advance(8);
                            self.skip_ws();
                            let name = self.name(element)?;
                            self.skip_ws();
                            let q = match self.peek() {
                                Some(q @ (b'"' | b'\'')) => q,
                                _ => {
                                    return Err(self.error(
                                        element,
                                        format!("entity '{name}': expected a quoted value"),
                                    ));
                                }
                            };
                            self.bump();
                            let s = self.pos;
                            while self.peek().is_some_and(|ch| ch != q) {
                                self.bump();
                            }
                            if self.peek().is_none() {
                                return Err(err_at(
                                    &self.file,
                                    l,
                                    c,
                                    element,
                                    "unterminated entity value",
                                ));
                            }
                            let v = String::from_utf8_lossy(&self.src[s..self.pos]).into_owned();
                            self.bump();
                            self.skip_past(">", "entity declaration", element)?;
                            self.entities.push((name, v));
                        } else if self.starts_with("<") {
                            self.skip_past(">", "declaration", element)?;
                        } else if self.bump().is_none() {
                            return Err(err_at(&self.file, l, c, element, "unterminated DOCTYPE"));
                        }
                    }
                }
                Some(_) => {
                    self.bump();
                }
            }
        }
    }

    fn entity(&mut self, out: &mut String, element: &str) -> Result<(), ModelError> {
        let (l, c) = (self.line, self.col);
        let start = self.pos;
        self.bump(); // '&'
        while let Some(ch) = self.peek() {
            if ch == b';' || self.pos - start > 64 {
                break;
            }
            self.bump();
        }
        if self.peek() != Some(b';') {
            return Err(err_at(
                &self.file,
                l,
                c,
                element,
                "unterminated entity reference",
            ));
        }
        let body = String::from_utf8_lossy(&self.src[start + 1..self.pos]).into_owned();
        self.bump();
        if let Some((_, v)) = self.entities.iter().find(|(k, _)| *k == body) {
            // Bounded, as browsers' parsers bound it: a short entity referenced many
            // times must not expand to gigabytes.
            if v.len() as u64 > self.expansion_left {
                return Err(ModelError {
                    location: Location {
                        file: (*self.file).clone(),
                        line: l,
                        column: c,
                        element: element.to_string(),
                    },
                    message: format!(
                        "expanding '&{body};' here exceeds the limit of {} bytes read and expanded per model",
                        self.expansion_max
                    ),
                    hint: Some("--max-model-bytes raises the limit".into()),
                });
            }
            self.expansion_left -= v.len() as u64;
            out.push_str(v);
            return Ok(());
        }
        let ch = match body.as_str() {
            "lt" => Some('<'),
            "gt" => Some('>'),
            "amp" => Some('&'),
            "quot" => Some('"'),
            "apos" => Some('\''),
            s if s.starts_with("#x") => u32::from_str_radix(&s[2..], 16)
                .ok()
                .and_then(char::from_u32),
            s if s.starts_with('#') => s[1..].parse::<u32>().ok().and_then(char::from_u32),
            _ => None,
        };
        match ch {
            Some(ch) => {
                out.push(ch);
                Ok(())
            }
            None => Err(err_at(
                &self.file,
                l,
                c,
                element,
                format!("unknown entity '&{body};'"),
            )),
        }
    }
    fn element(&mut self, parent_path: &str, depth: usize) -> Result<Node, ModelError> {
        if depth > 200 {
            return Err(self.error(parent_path, "elements nested more than 200 deep"));
        }
        let (line, column) = (self.line, self.col);
        if self.elements_left == 0 {
            return Err(self.error(
                parent_path,
                format!("more than {} elements in one model", self.elements_max),
            ));
        }
        self.elements_left -= 1;
        self.bump(); // '<'
        let name = self.name(parent_path)?;
        let path = join_path(parent_path, &name);
        let mut attrs = Vec::new();
        loop {
            self.skip_ws();
            match self.peek() {
                None => {
                    return Err(err_at(
                        &self.file,
                        line,
                        column,
                        &path,
                        "file ends inside a start tag",
                    ));
                }
                Some(b'/') => {
                    self.bump();
                    if self.peek() != Some(b'>') {
                        return Err(self.error(&path, "expected '>' after '/'"));
                    }
                    self.bump();
                    return Ok(Node {
                        name,
                        attrs,
                        children: Vec::new(),
                        text: String::new(),
                        file: self.file.clone(),
                        line,
                        column,
                        path,
                    });
                }
                Some(b'>') => {
                    self.bump();
                    break;
                }
                Some(_) => {
                    let key = self.name(&path)?;
                    self.skip_ws();
                    if self.peek() != Some(b'=') {
                        return Err(self.error(&path, format!("attribute '{key}' has no value")));
                    }
                    self.bump();
                    self.skip_ws();
                    let q = match self.peek() {
                        Some(q @ (b'"' | b'\'')) => q,
                        _ => {
                            return Err(self.error(
                                &path,
                                format!("attribute '{key}': expected a quoted value"),
                            ));
                        }
                    };
                    self.bump();
                    let mut val = String::new();
                    loop {
                        match self.peek() {
                            None => {
                                return Err(
                                    self.error(&path, "file ends inside an attribute value")
                                );
                            }
                            Some(c) if c == q => {
                                self.bump();
                                break;
                            }
                            Some(b'&') => self.entity(&mut val, &path)?,
                            Some(b'<') => {
                                return Err(self.error(&path, "'<' inside an attribute value"));
                            }
                            Some(_) => {
                                let s = self.pos;
                                self.bump();
                                while self.peek().is_some_and(|c| c & 0xC0 == 0x80) {
                                    self.bump();
                                }
                                val.push_str(&String::from_utf8_lossy(&self.src[s..self.pos]));
                            }
                        }
                    }
                    if attrs.len() >= MAX_ATTRIBUTES {
                        return Err(self.error(
                            &path,
                            format!("more than {MAX_ATTRIBUTES} attributes on one element"),
                        ));
                    }
                    if attrs.iter().any(|(k, _)| *k == key) {
                        return Err(self.error(&path, format!("duplicate attribute '{key}'")));
                    }
                    attrs.push((key, val));
                }
            }
        }
        // content
        let mut children = Vec::new();
        let mut text = String::new();
        loop {
            match self.peek() {
                None => {
                    return Err(err_at(
                        &self.file,
                        line,
                        column,
                        &path,
                        format!("file ends before </{name}> (truncated file or unclosed element)"),
                    ));
                }
                Some(b'<') => {
                    if self.starts_with("</") {
                        let (l, c) = (self.line, self.col);
                        self.advance(2);
                        let end = self.name(&path)?;
                        self.skip_ws();
                        if self.peek() != Some(b'>') {
                            return Err(self.error(&path, "expected '>' in end tag"));
                        }
                        self.bump();
                        if end != name {
                            return Err(err_at(
                                &self.file,
                                l,
                                c,
                                &path,
                                format!(
                                    "end tag </{end}> does not match <{name}> opened at line {line}"
                                ),
                            ));
                        }
                        break;
                    } else if self.starts_with("<!--") {
                        self.skip_past("-->", "comment", &path)?;
                    } else if self.starts_with("<![CDATA[") {
                        self.advance(9);
                        let s = self.pos;
                        self.skip_past("]]>", "CDATA section", &path)?;
                        let e = self.pos.saturating_sub(3).max(s);
                        text.push_str(&String::from_utf8_lossy(&self.src[s..e]));
                    } else if self.starts_with("<?") {
                        self.skip_past("?>", "processing instruction", &path)?;
                    } else if self.starts_with("<!") {
                        return Err(self.error(&path, "unexpected declaration inside an element"));
                    } else {
                        children.push(self.element(&path, depth + 1)?);
                    }
                }
                Some(b'&') => self.entity(&mut text, &path)?,
                Some(_) => {
                    let s = self.pos;
                    while let Some(c) = self.peek() {
                        if c == b'<' || c == b'&' {
                            break;
                        }
                        self.bump();
                    }
                    text.push_str(&String::from_utf8_lossy(&self.src[s..self.pos]));
                }
            }
        }
        Ok(Node {
            name,
            attrs,
            children,
            text,
            file: self.file.clone(),
            line,
            column,
            path,
        })
    }
}

/// Parse XML text; `file` is used for locations only. Entity expansion is
/// bounded by [`DEFAULT_MAX_MODEL_BYTES`].
pub fn parse_str(src: &str, file: &Path) -> Result<Node, ModelError> {
    parse_str_within(src, file, &mut Budget::default())
}

/// Parse XML text, charging the text produced by entity expansion to `budget`.
/// Line ends are normalised first as XML §2.11 says (CR LF and a lone CR become LF).
pub fn parse_str_within(src: &str, file: &Path, budget: &mut Budget) -> Result<Node, ModelError> {
    let normalised;
    let src = if src.contains('\r') {
        normalised = src.replace("\r\n", "\n").replace('\r', "\n");
        normalised.as_str()
    } else {
        src
    };
    let left = budget.left();
    let mut p = Parser {
        src: src.as_bytes(),
        pos: 0,
        line: 1,
        col: 1,
        file: Arc::new(file.to_path_buf()),
        entities: Vec::new(),
        expansion_left: left,
        expansion_max: budget.max_bytes,
        elements_left: budget.max_elements.saturating_sub(budget.elements),
        elements_max: budget.max_elements,
    };
    let elements_before = p.elements_left;
    // skip a UTF-8 byte order mark
    if p.starts_with("\u{feff}") {
        p.pos += 3;
    }
    if !p.skip_misc("")? {
        return Err(p.error("", "no root element (empty or truncated file)"));
    }
    let root = p.element("", 0);
    budget.used_bytes += left - p.expansion_left;
    budget.elements += elements_before - p.elements_left;
    let root = root?;
    if p.skip_misc(&root.name)? {
        return Err(p.error(&root.name, "content after the root element"));
    }
    Ok(root)
}

/// Read and parse an XML file within a fresh [`Budget::default`].
pub fn parse_file(path: &Path) -> Result<Node, ModelError> {
    parse_file_within(path, &mut Budget::default())
}

/// Read and parse an XML file, charging its bytes (and its entity expansion) and
/// one file to `budget`; over either limit is an error naming the file.
pub fn parse_file_within(path: &Path, budget: &mut Budget) -> Result<Node, ModelError> {
    budget.files += 1;
    if budget.files > budget.max_files {
        return Err(file_error(
            path,
            format!(
                "more than {} files read for one model (each include counts every time it is met)",
                budget.max_files
            ),
            Some("an include loop or an include bomb: check the file= attributes".into()),
        ));
    }
    let left = budget.left();
    let bytes = read_bounded(path, left, "--max-model-bytes raises the limit").map_err(|mut e| {
        if let Some((size, _)) = e.message.split_once(", over the limit")
            && left < budget.max_bytes
        {
            e.message = format!(
                "{size}, over the {left} bytes left of the limit of {} bytes per model (all its files and entity expansion together)",
                budget.max_bytes
            );
        }
        e
    })?;
    budget.used_bytes += bytes.len() as u64;
    let src = String::from_utf8_lossy(&bytes);
    parse_str_within(&src, path, budget)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn positions_and_entities() {
        let n = parse_str(
            "<?xml version=\"1.0\"?>\n<!-- c -->\n<a x='1'>\n  <b>1 &lt; 2</b>\n  <c/>\n</a>\n",
            Path::new("t.xml"),
        )
        .unwrap();
        assert_eq!(n.name, "a");
        assert_eq!(n.attr("x"), Some("1"));
        let b = n.child("b").unwrap();
        assert_eq!((b.line, b.column), (4, 3));
        assert_eq!(b.text, "1 < 2");
        assert_eq!(b.path, "a/b");
        assert!(n.child("c").is_some());
    }
    #[test]
    fn located_errors() {
        let e = parse_str("<a>\n<b>\n</a>", Path::new("t.xml")).unwrap_err();
        assert_eq!(e.location.line, 3);
        assert!(e.message.contains("does not match"));
        let e = parse_str("<a>\n<b>", Path::new("t.xml")).unwrap_err();
        assert_eq!(e.location.line, 2);
        assert!(e.message.contains("truncated"));
        assert!(parse_str("", Path::new("t.xml")).is_err());
        assert!(parse_str("<a>&bogus;</a>", Path::new("t.xml")).is_err());
    }
}
