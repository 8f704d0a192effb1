//! One self-contained HTML5 page for a sweep: inline CSS, inline SVG maps, no
//! scripts and nothing fetched from the network. The page is also well-formed
//! XML (void elements are self-closed), so an XML parser can check it.

use std::fmt::Write as _;

/// One section of the page: a heading, an inline SVG and its caption.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct HtmlSection {
    /// The section's heading (plain text; escaped).
    pub title: String,
    /// The SVG text (an `<?xml ...?>` prolog, DOCTYPE or leading comments are
    /// dropped before inlining). Text that is not an `<svg>` element is shown
    /// escaped in a `<pre>` instead of being inlined.
    pub svg: String,
    /// The caption under the SVG (plain text; escaped).
    pub caption: String,
}

const CSS: &str = "
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1100px; padding: 0 1em; color: #111; background: #fff; line-height: 1.4; }
header h1 { font-size: 1.6em; margin: 0 0 0.6em 0; }
h2 { font-size: 1.2em; margin: 1.6em 0 0.5em 0; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
table.meta { border-collapse: collapse; margin: 0.5em 0 1em 0; }
table.meta th, table.meta td { text-align: left; vertical-align: top; padding: 0.25em 0.8em 0.25em 0; border-bottom: 1px solid #e4e4e4; }
table.meta th { font-weight: 600; white-space: nowrap; }
pre { background: #f4f4f4; border: 1px solid #ddd; padding: 0.6em 0.8em; overflow-x: auto; white-space: pre-wrap; word-break: break-all; }
nav ol { margin: 0.3em 0 1em 1.2em; padding: 0; }
figure { margin: 0.5em 0 1em 0; }
figure svg { max-width: 100%; height: auto; display: block; }
figcaption { font-size: 0.92em; color: #333; margin-top: 0.4em; max-width: 60em; }
ul.notes li { margin: 0.2em 0; }
";

/// The whole page: a header with the title, the `meta` table (model, options,
/// grid, fq version, ...), the command that made the page in a `<pre>`, a list of
/// the sections, each section (heading, inline SVG, caption), then the notes.
/// All text is escaped; nothing is loaded from anywhere.
pub fn page(
    title: &str,
    meta: &[(String, String)],
    command: &str,
    sections: &[HtmlSection],
    notes: &[String],
) -> String {
    page_with_text(title, meta, command, None, sections, notes)
}

/// As [`page`], with a preformatted text block (a heading and its text, e.g. the
/// terminal report) after the command and before the sections.
pub fn page_with_text(
    title: &str,
    meta: &[(String, String)],
    command: &str,
    text: Option<(&str, &str)>,
    sections: &[HtmlSection],
    notes: &[String],
) -> String {
    let mut h = String::with_capacity(
        4096 + sections
            .iter()
            .map(|s| s.svg.len() + s.caption.len())
            .sum::<usize>(),
    );
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n");
    h.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n");
    let _ = writeln!(h, "<title>{}</title>", esc(title));
    let _ = writeln!(h, "<style>{CSS}</style>\n</head>\n<body>");
    let _ = writeln!(h, "<header><h1>{}</h1></header>", esc(title));
    if !meta.is_empty() {
        h.push_str("<table class=\"meta\"><tbody>\n");
        for (k, v) in meta {
            let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
        }
        h.push_str("</tbody></table>\n");
    }
    if !command.is_empty() {
        let _ = writeln!(
            h,
            "<h2>Command</h2>\n<pre class=\"command\">{}</pre>",
            esc(command)
        );
    }
    if let Some((heading, body)) = text {
        let _ = writeln!(
            h,
            "<h2>{}</h2>\n<pre class=\"command\">{}</pre>",
            esc(heading),
            esc(body)
        );
    }
    if sections.len() > 1 {
        h.push_str("<nav><ol>\n");
        for (i, s) in sections.iter().enumerate() {
            let _ = writeln!(
                h,
                "<li><a href=\"#section-{}\">{}</a></li>",
                i + 1,
                esc(&s.title)
            );
        }
        h.push_str("</ol></nav>\n");
    }
    for (i, s) in sections.iter().enumerate() {
        let _ = writeln!(
            h,
            "<section id=\"section-{}\">\n<h2>{}</h2>\n<figure>",
            i + 1,
            esc(&s.title)
        );
        match inline_svg(&s.svg) {
            Some(svg) => {
                h.push_str(svg);
                h.push('\n');
            }
            None if s.svg.trim().is_empty() => h.push_str("<p class=\"no-image\">(no image)</p>\n"),
            None => {
                let _ = writeln!(
                    h,
                    "<p class=\"no-image\">(not an SVG image:)</p><pre>{}</pre>",
                    esc(&s.svg)
                );
            }
        }
        if !s.caption.is_empty() {
            let _ = writeln!(h, "<figcaption>{}</figcaption>", esc(&s.caption));
        }
        h.push_str("</figure>\n</section>\n");
    }
    if !notes.is_empty() {
        h.push_str("<h2>Notes</h2>\n<ul class=\"notes\">\n");
        for n in notes {
            let _ = writeln!(h, "<li>{}</li>", esc(n));
        }
        h.push_str("</ul>\n");
    }
    h.push_str("</body>\n</html>\n");
    h
}

/// The `<svg ...>...</svg>` element of an SVG document: leading whitespace, an
/// `<?xml ...?>` prolog, a DOCTYPE and comments are dropped; None when what is
/// left does not start with `<svg` and end with `</svg>`.
fn inline_svg(svg: &str) -> Option<&str> {
    let mut s = svg.trim_start_matches('\u{feff}').trim();
    loop {
        if let Some(rest) = s.strip_prefix("<?") {
            s = rest.split_once("?>")?.1.trim_start();
        } else if let Some(rest) = s.strip_prefix("<!--") {
            s = rest.split_once("-->")?.1.trim_start();
        } else if s
            .get(..9)
            .is_some_and(|p| p.eq_ignore_ascii_case("<!DOCTYPE"))
        {
            // An internal subset ("[ ... ]>") may hold '>' itself.
            let end = match (s.find('['), s.find('>')) {
                (Some(b), Some(g)) if b < g => s.find("]>")? + 2,
                (_, Some(g)) => g + 1,
                _ => return None,
            };
            s = s[end..].trim_start();
        } else {
            break;
        }
    }
    let starts = s.starts_with("<svg")
        && s[4..].starts_with(|c: char| c.is_ascii_whitespace() || c == '>' || c == '/');
    (starts && (s.ends_with("</svg>") || s.ends_with("/>"))).then_some(s)
}

/// Escape text for HTML content and attributes (control characters other than
/// tab and newline become spaces: they are not allowed in HTML or XML).
/// Escape text for HTML (`&`, `<`, `>`, `"`, `'`).
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::maps::{Boundary, Cell, MapGrid, contour_map_svg, level_map_svg};

    fn sample_sections() -> Vec<HtmlSection> {
        let grid = MapGrid {
            alt_m: vec![0.0, 3000.0, 6000.0],
            speed: vec![100.0, 150.0, 200.0],
            speed_label: "TAS, m/s".to_string(),
        };
        let cells: Vec<Cell> = (0..9)
            .map(|i| match i {
                0 => Cell::Untrimmed {
                    reason: "saturated: elevator".to_string(),
                },
                _ => Cell::Trimmed {
                    level: Some(1 + (i % 3) as u8),
                    regime: None,
                },
            })
            .collect();
        let values: Vec<Option<f64>> = (0..9).map(|i| Some(0.1 * f64::from(i))).collect();
        let b = [Boundary {
            value: 0.35,
            label: "Level 1 min 0.35".to_string(),
        }];
        vec![
            HtmlSection {
                title: "Level <map> & \"more\"".to_string(),
                svg: level_map_svg(&grid, "Level", &cells),
                caption: "Levels: 1 < 2 < 3 & 'quoted'".to_string(),
            },
            HtmlSection {
                title: "zeta_sp".to_string(),
                svg: contour_map_svg(&grid, "zeta_sp", "zeta_sp", &values, &cells, &b),
                caption: String::new(),
            },
            HtmlSection {
                title: "with a prolog".to_string(),
                svg: "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- c -->\n<!DOCTYPE svg>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><rect width=\"10\" height=\"10\"/></svg>\n".to_string(),
                caption: "prolog dropped".to_string(),
            },
            HtmlSection {
                title: "not an svg".to_string(),
                svg: "<script>alert(1)</script>".to_string(),
                caption: String::new(),
            },
        ]
    }

    fn sample_page() -> String {
        page(
            "fq sweep <c172> & \"friends\"",
            &[
                ("model".to_string(), "c172 <x>".to_string()),
                ("fq version".to_string(), "0.1.0".to_string()),
            ],
            "fq sweep --alt 0:6000:3 --speed '100:200:3' > out.html && echo \"done\"",
            &sample_sections(),
            &["a note with <b>tags</b> & ampersands".to_string()],
        )
    }

    /// Every `<svg>...</svg>` in the page.
    fn inline_svgs(html: &str) -> Vec<&str> {
        let mut out = Vec::new();
        let mut rest = html;
        while let Some(start) = rest.find("<svg") {
            let Some(len) = rest[start..].find("</svg>") else {
                break;
            };
            out.push(&rest[start..start + len + 6]);
            rest = &rest[start + len + 6..];
        }
        out
    }

    #[test]
    fn every_inline_svg_parses() {
        let html = sample_page();
        let svgs = inline_svgs(&html);
        assert_eq!(svgs.len(), 3, "three images inlined, the non-SVG is not");
        let opt = resvg::usvg::Options::default();
        for svg in svgs {
            resvg::usvg::Tree::from_str(svg, &opt).unwrap_or_else(|e| panic!("{e}: {svg}"));
        }
        assert!(!html.contains("<?xml"));
        assert!(!html.contains("<!-- c -->"));
        assert!(!html.contains("<!DOCTYPE svg"));
        assert!(html.starts_with("<!DOCTYPE html>"));
    }

    #[test]
    fn text_is_escaped() {
        let html = sample_page();
        assert!(html.contains("<title>fq sweep &lt;c172&gt; &amp; &quot;friends&quot;</title>"));
        assert!(html.contains("<h1>fq sweep &lt;c172&gt; &amp; &quot;friends&quot;</h1>"));
        assert!(html.contains("<td>c172 &lt;x&gt;</td>"));
        assert!(html.contains(
            "<pre class=\"command\">fq sweep --alt 0:6000:3 --speed &#39;100:200:3&#39; &gt; out.html &amp;&amp; echo &quot;done&quot;</pre>"
        ));
        assert!(html.contains("<h2>Level &lt;map&gt; &amp; &quot;more&quot;</h2>"));
        assert!(
            html.contains(
                "<figcaption>Levels: 1 &lt; 2 &lt; 3 &amp; &#39;quoted&#39;</figcaption>"
            )
        );
        assert!(html.contains("<li>a note with &lt;b&gt;tags&lt;/b&gt; &amp; ampersands</li>"));
        assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"));
        assert!(!html.contains("<script"), "no script, none injected");
        assert_eq!(esc("\u{1}a\tb\n"), " a\tb\n");
    }

    /// The page is well-formed XML as a whole (tags balanced, entities valid).
    #[test]
    fn page_is_well_formed() {
        for html in [sample_page(), page("", &[], "", &[], &[])] {
            let mut reader = quick_xml::Reader::from_str(&html);
            reader.config_mut().check_end_names = true;
            let mut depth = 0i64;
            loop {
                match reader.read_event() {
                    Ok(quick_xml::events::Event::Start(_)) => depth += 1,
                    Ok(quick_xml::events::Event::End(_)) => depth -= 1,
                    Ok(quick_xml::events::Event::Eof) => break,
                    Ok(_) => {}
                    Err(e) => panic!("not well-formed at {}: {e}", reader.buffer_position()),
                }
            }
            assert_eq!(depth, 0, "balanced");
        }
    }

    #[test]
    fn prolog_and_odd_svg_strings() {
        assert_eq!(inline_svg("  <svg/>  "), Some("<svg/>"));
        assert_eq!(
            inline_svg("<?xml version=\"1.0\"?><!DOCTYPE svg [ <!ENTITY a \">\"> ]><svg></svg>"),
            Some("<svg></svg>")
        );
        assert_eq!(inline_svg(""), None);
        assert_eq!(inline_svg("<?xml"), None);
        assert_eq!(inline_svg("<svgfoo></svgfoo>"), None);
        assert_eq!(inline_svg("<!DOCTYPE"), None);
        assert_eq!(inline_svg("<svg>unterminated"), None);
        // An empty or broken image still makes a page.
        let p = page(
            "t",
            &[],
            "",
            &[HtmlSection {
                svg: String::new(),
                ..Default::default()
            }],
            &[],
        );
        assert!(p.contains("(no image)"));
    }
}
