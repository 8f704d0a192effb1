//! TEMPORARY placeholder for the self-contained HTML page.
/// One section of the page.
pub struct HtmlSection {
    /// Heading.
    pub title: String,
    /// Inline SVG.
    pub svg: String,
    /// Caption.
    pub caption: String,
}
/// The page.
pub fn page(
    title: &str,
    _meta: &[(String, String)],
    _command: &str,
    sections: &[HtmlSection],
    _notes: &[String],
) -> String {
    let mut s = format!("<!DOCTYPE html><html><head><title>{title}</title></head><body>");
    for x in sections {
        s.push_str(&x.svg);
    }
    s.push_str("</body></html>");
    s
}
