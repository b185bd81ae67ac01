//! A plot's frame and axes: the `<svg>` element with its title and description, the plot
//! area inside the margins, a y axis of grid lines and tick labels, labels and titles
//! under the area.
//!
//! The parts carry classes (`grid`, `tick`, `axis-label`) for a page's CSS and
//! presentation attributes for where none applies (the end screen's plot styles only its
//! dots, the sweep's file has no stylesheet); CSS wins over presentation attributes, so a
//! styled page looks as its CSS says.

use maud::{html, Markup};

use super::{px, Axis};

/// A plot's size in px and its margins, which hold the axes' labels; the plot area is
/// what is left inside them.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    pub width: f64,
    pub height: f64,
    pub left: f64,
    pub right: f64,
    pub top: f64,
    pub bottom: f64,
}

/// What a plot is, for its `<svg>` element.
pub struct Frame<'a> {
    /// The class a page's CSS knows the plot by (none for a file of its own).
    pub class: Option<&'a str>,
    /// Its accessible name, also shown as a tooltip.
    pub title: &'a str,
    /// How to read it, when the title is not enough.
    pub description: Option<&'a str>,
    /// A file of its own (the sweep's), not part of a page: it carries its size and font,
    /// which no page's CSS sets for it.
    pub standalone: bool,
}

impl Layout {
    pub const fn area_width(&self) -> f64 {
        self.width - self.left - self.right
    }

    pub const fn area_height(&self) -> f64 {
        self.height - self.top - self.bottom
    }

    pub const fn area_right(&self) -> f64 {
        self.width - self.right
    }

    pub const fn area_bottom(&self) -> f64 {
        self.height - self.bottom
    }

    /// The x of `v` on `axis`, which spans the plot area's width.
    pub fn x(&self, axis: &Axis, v: f64) -> f64 {
        self.left + self.area_width() * axis.frac(v)
    }

    /// The y of `v` on `axis`, which spans the plot area's height upwards.
    pub fn y(&self, axis: &Axis, v: f64) -> f64 {
        self.top + self.area_height() * (1.0 - axis.frac(v))
    }

    /// The `<svg>` element of `frame` around `body`. Named by an `aria-label` when it has
    /// only a title, by its `<title>` and `<desc>` (`aria-labelledby`, ids from the title)
    /// when it has a description too.
    pub fn frame(&self, frame: &Frame, body: Markup) -> Markup {
        let view_box = format!("0 0 {} {}", self.width, self.height);
        let id = frame.title.replace(' ', "-").to_lowercase();
        let labelled_by = frame.description.map(|_| format!("t-{id} d-{id}"));
        let label = frame.description.is_none().then_some(frame.title);
        let (width, height, font_family, font_size) = if frame.standalone {
            (Some(self.width), Some(self.height), Some("sans-serif"), Some("12"))
        } else {
            (None, None, None, None)
        };
        html! {
            svg class=[frame.class] xmlns="http://www.w3.org/2000/svg" viewBox=(view_box)
                width=[width] height=[height] font-family=[font_family] font-size=[font_size]
                role="img" aria-label=[label] aria-labelledby=[labelled_by] {
                @if let Some(description) = frame.description {
                    title id={ "t-" (id) } { (frame.title) }
                    desc id={ "d-" (id) } { (description) }
                } @else {
                    title { (frame.title) }
                }
                (body)
            }
        }
    }

    /// A grid line across the area at each of `axis`' ticks, its label left of the area,
    /// and the axis' title turned along it.
    pub fn y_axis(&self, axis: &Axis, title: &str) -> Markup {
        html! {
            @for t in axis.ticks() {
                @let y = self.y(axis, t);
                line class="grid" x1=(self.left) x2=(self.area_right()) y1=(px(y)) y2=(px(y)) stroke="#e4e4e0" {}
                text class="tick" x=(self.left - 6.0) y=(px(y + 4.0)) text-anchor="end" font-size="12" fill="#333" {
                    (axis.label(t))
                }
            }
            text class="axis-label" transform={ "translate(14 " (px(self.top + self.area_height() / 2.0)) ") rotate(-90)" }
                text-anchor="middle" font-size="13" { (title) }
        }
    }

    /// A label under the area at `x`: a tick's value, a group's name.
    pub fn x_label(&self, x: f64, text: &str) -> Markup {
        html! {
            text class="tick" x=(px(x)) y=(px(self.area_bottom() + 18.0)) text-anchor="middle" font-size="12" fill="#333" {
                (text)
            }
        }
    }

    /// A smaller second line under a label: a group's count.
    pub fn x_note(&self, x: f64, text: &str) -> Markup {
        html! {
            text class="tick count" x=(px(x)) y=(px(self.area_bottom() + 34.0)) text-anchor="middle" font-size="11" fill="#555" {
                (text)
            }
        }
    }

    /// The x axis' title, centred under its labels.
    pub fn x_title(&self, title: &str) -> Markup {
        html! {
            text class="axis-label" x=(px(self.left + self.area_width() / 2.0)) y=(px(self.height - 8.0))
                text-anchor="middle" font-size="13" { (title) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAYOUT: Layout = Layout {
        width: 200.0,
        height: 100.0,
        left: 20.0,
        right: 10.0,
        top: 10.0,
        bottom: 20.0,
    };

    #[test]
    fn the_area_is_inside_the_margins() {
        let axis = Axis::nice(0.0, 10.0, 5.0);
        assert_eq!((LAYOUT.x(&axis, 0.0), LAYOUT.x(&axis, 10.0)), (20.0, 190.0));
        assert_eq!((LAYOUT.y(&axis, 0.0), LAYOUT.y(&axis, 10.0)), (80.0, 10.0));
    }

    #[test]
    fn the_frame_is_named_by_its_title_or_by_title_and_description() {
        let body = html! { circle r="1" {} };
        let plain = Frame {
            class: Some("plot"),
            title: "Times <of> \"x\"",
            description: None,
            standalone: false,
        };
        let svg = LAYOUT.frame(&plain, body.clone()).into_string();
        assert!(svg.starts_with(
            "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 200 100\" role=\"img\" aria-label=\"Times &lt;of&gt; &quot;x&quot;\">"
        ), "{svg}");
        assert!(
            svg.ends_with("<title>Times &lt;of&gt; &quot;x&quot;</title><circle r=\"1\"></circle></svg>"),
            "{svg}"
        );
        let described = Frame {
            class: None,
            title: "Time by n",
            description: Some("Boxes."),
            standalone: true,
        };
        let svg = LAYOUT.frame(&described, body).into_string();
        assert!(
            svg.contains("width=\"200\" height=\"100\" font-family=\"sans-serif\""),
            "{svg}"
        );
        assert!(svg.contains("aria-labelledby=\"t-time-by-n d-time-by-n\""), "{svg}");
        assert!(svg.contains("<title id=\"t-time-by-n\">Time by n</title><desc id=\"d-time-by-n\">Boxes.</desc>"));
    }

    #[test]
    fn labels_are_text_whatever_they_say() {
        let axis = Axis::nice(0.0, 10.0, 5.0);
        let y = LAYOUT.y_axis(&axis, "time (s)").into_string();
        assert_eq!(y.matches("class=\"grid\"").count(), 6);
        assert!(y.contains(">10</text>") && y.contains(">time (s)</text>"));
        let x = LAYOUT.x_label(50.0, "<b>").into_string();
        assert!(x.contains(">&lt;b&gt;</text>"), "{x}");
        assert!(LAYOUT
            .x_note(50.0, "n=3")
            .into_string()
            .contains("class=\"tick count\""));
        assert!(LAYOUT.x_title("<i>").into_string().contains(">&lt;i&gt;</text>"));
    }
}
