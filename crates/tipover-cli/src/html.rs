//! What the HTML pages share (`report` and `check all`): text escaped for
//! XHTML, and the style sheet. The pages are well-formed XML (every element
//! closed, text escaped), so that tests can parse them.

/// Text for HTML and XML: `&`, `<`, `>` and quotes escaped.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// The pages' style sheet (inline: a page loads nothing).
pub const STYLE: &str = "
body { font-family: sans-serif; max-width: 1400px; margin: 1em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; } h2 { border-bottom: 1px solid #bbb; padding-bottom: 0.2em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.side { display: flex; flex-wrap: wrap; gap: 1em; }
.side > div { flex: 1 1 600px; min-width: 0; }
svg.figure { width: 100%; height: auto; }\n#stability-map svg.figure { max-width: 1000px; }
.worse { color: #b2182b; } .better { color: #2166ac; }
p.note { color: #555; font-size: 0.9em; }
";
