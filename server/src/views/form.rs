//! Pieces of the settings forms (the sandbox's, /watch's).

use maud::{html, Markup};

/// The options of a `<select>` over `names`, `selected` marked; `own` first, when given,
/// as the option of the empty value (the game's or world's own setting), marked when
/// `selected` is empty.
pub fn options<S: AsRef<str>>(names: &[S], selected: &str, own: Option<&str>) -> Markup {
    html! {
        @if let Some(own) = own {
            option value="" selected[selected.is_empty()] { (own) }
        }
        @for name in names {
            @let name = name.as_ref();
            option value=(name) selected[name == selected] { (name) }
        }
    }
}
