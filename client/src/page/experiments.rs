//! The experiments a server loaded from files reach the client with the page: their
//! definitions in `<script type="application/json" id="experiment-definitions">` (a JSON array
//! of sources, `server/src/views/mod.rs`). The client registers them before it looks any game
//! up, so a loaded experiment plays, previews and replays with the very definition the server
//! verifies it by.

/// Registers the page's definitions (none on a page without the element).
pub fn register_from_page() -> Result<(), String> {
    let Some(element) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("experiment-definitions"))
    else {
        return Ok(());
    };
    let text = element.text_content().unwrap_or_default();
    let sources: Vec<String> =
        serde_json::from_str(&text).map_err(|e| format!("the page's experiment definitions do not parse: {e}"))?;
    let definitions = sources
        .iter()
        // The server loaded each in full before it served the page.
        .map(|s| swarm_core::experiment::load_checked_source(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("an experiment of this page does not load: {e}"))?;
    swarm_core::games::register(definitions).map_err(|e| e.to_string())?;
    Ok(())
}
