//! The site's stylesheet judged against WCAG AA (tests only): every pair of a text colour
//! and the background it is shown on has 4.5:1 (3:1 for the stars, which are graphics,
//! and for the focus ring against what is around it), every text and background colour
//! comes from a custom property these pairs check, and keyboard focus is never hidden.
//!
//! The pairs are written down here because which text sits on which background is a fact
//! of the pages (server/src/routes), not of the CSS: a new text colour makes
//! `colours_come_from_checked_properties` fail until its pairs are added below.

use crate::colour::{contrast, parse};

const SITE_CSS: &str = include_str!("../../static/css/site.css");

/// (where, text colour, background, least ratio), by custom property.
const PAIRS: &[(&str, &str, &str, f64)] = &[
    ("body text", "--text", "--background", 4.5),
    (
        "text on cards, the consent, the end screen, plots",
        "--text",
        "--surface",
        4.5,
    ),
    ("the consent's notice", "--text", "--notice-background", 4.5),
    ("footer, loading, parameter names", "--muted", "--background", 4.5),
    ("parameter names on cards, plot ticks", "--muted", "--surface", 4.5),
    ("links", "--accent", "--background", 4.5),
    ("links on cards, unpressed /watch buttons", "--accent", "--surface", 4.5),
    ("links in the notice", "--accent", "--notice-background", 4.5),
    ("hovered links", "--accent-hover", "--background", 4.5),
    ("hovered links on cards", "--accent-hover", "--surface", 4.5),
    ("the header's name and links", "--header-text", "--header", 4.5),
    ("buttons", "--on-accent", "--accent", 4.5),
    ("hovered buttons", "--on-accent", "--accent-hover", 4.5),
    ("the end screen's key: others", "--key-other", "--surface", 4.5),
    ("the end screen's key: yours", "--key-mine", "--surface", 4.5),
    (
        "the end screen's key: the original site's players",
        "--key-original",
        "--surface",
        4.5,
    ),
    // Stars are pictures of a count (WCAG 1.4.11: 3:1); filled and empty differ in shape.
    ("stars", "--star", "--surface", 3.0),
    ("empty stars", "--star-empty", "--surface", 3.0),
    // The focus ring is drawn 2 px outside the element, on whatever is around it.
    ("focus ring on the page", "--focus", "--background", 3.0),
    ("focus ring on cards", "--focus", "--surface", 3.0),
    ("focus ring in the notice", "--focus", "--notice-background", 3.0),
    ("focus ring in the header", "--focus", "--header", 3.0),
];

/// Backgrounds with no text on them: the game field (drawn over by the client).
const BACKGROUNDS_WITHOUT_TEXT: &[&str] = &["--field"];

/// Values a colour property may have that are no colour of their own.
const KEYWORDS: &[&str] = &["inherit", "transparent", "currentcolor", "none", "initial", "unset"];

struct Rule {
    selector: String,
    declarations: Vec<(String, String)>,
}

/// The rules of a stylesheet, nested ones (in @media) flattened; comments dropped. Enough
/// CSS for our own file: no strings containing braces.
fn rules(css: &str) -> Vec<Rule> {
    let mut text = String::new();
    let mut rest = css;
    while let Some(start) = rest.find("/*") {
        text.push_str(&rest[..start]);
        let end = rest[start..].find("*/").expect("unterminated comment") + start + 2;
        rest = &rest[end..];
    }
    text.push_str(rest);

    let mut out = Vec::new();
    let mut selectors: Vec<String> = Vec::new();
    let mut buffer = String::new();
    for c in text.chars() {
        match c {
            '{' => selectors.push(std::mem::take(&mut buffer).trim().to_owned()),
            '}' => {
                let selector = selectors.pop().expect("unbalanced braces");
                let body = std::mem::take(&mut buffer);
                let declarations: Vec<(String, String)> = body
                    .split(';')
                    .filter_map(|d| d.split_once(':'))
                    .map(|(p, v)| (p.trim().to_ascii_lowercase(), v.trim().to_owned()))
                    .collect();
                if !declarations.is_empty() {
                    out.push(Rule { selector, declarations });
                }
            }
            c => buffer.push(c),
        }
    }
    assert!(selectors.is_empty(), "unbalanced braces");
    out
}

/// The custom properties of `:root`.
fn properties(rules: &[Rule]) -> Vec<(String, String)> {
    rules
        .iter()
        .filter(|r| r.selector == ":root")
        .flat_map(|r| r.declarations.iter().filter(|(p, _)| p.starts_with("--")).cloned())
        .collect()
}

fn property<'a>(properties: &'a [(String, String)], name: &str) -> &'a str {
    properties
        .iter()
        .find(|(p, _)| p == name)
        .map(|(_, v)| v.as_str())
        .unwrap_or_else(|| panic!("site.css has no {name} in :root"))
}

/// The custom property a value names, `var(--name)` (a fallback is not allowed: it would
/// be a colour no pair checks).
fn var_name(value: &str) -> Option<&str> {
    value.trim().strip_prefix("var(")?.strip_suffix(')').map(str::trim)
}

#[test]
fn every_text_background_pair_passes_wcag_aa() {
    let all = rules(SITE_CSS);
    let props = properties(&all);
    let mut failures = Vec::new();
    for (place, text, background, least) in PAIRS {
        let (t, b) = (property(&props, text), property(&props, background));
        let ratio = contrast(parse(t).unwrap(), parse(b).unwrap());
        if ratio < *least {
            failures.push(format!(
                "{place}: {text} {t} on {background} {b} is {ratio:.2}:1, needs {least}:1"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn colours_come_from_checked_properties() {
    let all = rules(SITE_CSS);
    let foregrounds: Vec<&str> = PAIRS.iter().map(|p| p.1).collect();
    let backgrounds: Vec<&str> = PAIRS
        .iter()
        .map(|p| p.2)
        .chain(BACKGROUNDS_WITHOUT_TEXT.iter().copied())
        .collect();
    let mut failures = Vec::new();
    for rule in all.iter().filter(|r| r.selector != ":root") {
        for (prop, value) in &rule.declarations {
            let checked = match prop.as_str() {
                "color" => &foregrounds,
                "background" | "background-color" => &backgrounds,
                _ => continue,
            };
            if KEYWORDS.contains(&value.to_ascii_lowercase().as_str()) {
                continue;
            }
            match var_name(value) {
                Some(name) if checked.contains(&name) => {}
                Some(name) => failures.push(format!(
                    "{} {{ {prop}: {value} }}: {name} is in no pair of css_contrast.rs",
                    rule.selector
                )),
                None => failures.push(format!(
                    "{} {{ {prop}: {value} }}: use a custom property, so its contrast is checked",
                    rule.selector
                )),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn keyboard_focus_is_never_hidden() {
    let all = rules(SITE_CSS);
    let ring = all
        .iter()
        .find(|r| r.selector == ":focus-visible")
        .expect("a :focus-visible rule for every element");
    let outline = ring
        .declarations
        .iter()
        .find(|(p, _)| p == "outline")
        .map(|(_, v)| v.as_str())
        .expect("the :focus-visible rule draws an outline");
    assert!(
        outline.contains("var(--focus)") && outline.contains("solid"),
        "{outline}"
    );
    let width: f64 = outline
        .split_whitespace()
        .find_map(|w| w.strip_suffix("px")?.parse().ok())
        .expect("an outline width in px");
    assert!(width >= 2.0, "a focus ring of {width} px is too thin to see");
    for rule in &all {
        for (prop, value) in &rule.declarations {
            let v = value.to_ascii_lowercase();
            let hides = match prop.as_str() {
                "outline" => v == "none" || v == "0" || v.starts_with("0 "),
                "outline-style" => v == "none",
                "outline-width" => v == "0" || v == "0px",
                _ => false,
            };
            assert!(!hides, "{} {{ {prop}: {value} }} hides the focus ring", rule.selector);
        }
    }
}

#[test]
fn the_parser_reads_nested_rules_and_skips_comments() {
    let css = ":root { --a: #fff; /* x: y; */ --b: #000 }\n@media (min-width: 1px) { p:hover { color: var(--a); } }";
    let all = rules(css);
    assert_eq!(all.len(), 2);
    assert_eq!(property(&properties(&all), "--b"), "#000");
    assert_eq!(all[1].selector, "p:hover");
    assert_eq!(all[1].declarations, [("color".to_owned(), "var(--a)".to_owned())]);
    assert_eq!(var_name(" var( --a ) "), Some("--a"));
    assert_eq!(var_name("#fff"), None);
}
