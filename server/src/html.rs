//! The shared page layout and HTML escaping. Every string interpolated into HTML goes
//! through [`escape`], including our own constants, so no call site has to decide whether
//! a value is safe.

use axum::response::Html;

/// Escapes text for use in HTML element content and in quoted attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A complete page: `title` is plain text (escaped here), `body` is HTML already built with
/// [`escape`].
pub fn page(title: &str, body: &str) -> Html<String> {
    Html(format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title} – SwarmControl</title>
<link rel="stylesheet" href="/static/css/site.css">
<link rel="icon" href="/static/favicon.svg" type="image/svg+xml">
</head>
<body>
<header class="site-header"><a class="site-name" href="/">SwarmControl</a><nav class="site-nav"><a href="/">Games</a> <a href="/watch">Watch the AI</a> <a href="/results">Results</a></nav></header>
<main>
{body}
</main>
<footer class="site-footer">SwarmControl: a research platform for controlling robot swarms.</footer>
</body>
</html>
"#,
        title = escape(title),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_every_markup_character() {
        assert_eq!(
            escape(r#"<a href="x">'&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;"
        );
        assert_eq!(escape("plain – text"), "plain – text");
    }

    #[test]
    fn page_escapes_the_title() {
        assert!(page("<script>", "")
            .0
            .contains("<title>&lt;script&gt; – SwarmControl</title>"));
    }
}
