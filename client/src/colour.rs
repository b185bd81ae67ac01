//! Colour arithmetic for the accessibility tests (compiled for tests only): CSS colour
//! parsing, alpha compositing, WCAG 2 contrast ratios, colour-vision-deficiency simulation
//! and the CIEDE2000 colour difference.
//!
//! Used by the checks of the field's palette ([`crate::render`]) and of the site's
//! stylesheet ([`crate::css_contrast`]), so both judge colours the same way.

/// An sRGB colour with 8-bit channels as CSS writes them, and an opacity in 0..=1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rgba {
    pub r: f64,
    pub g: f64,
    pub b: f64,
    pub a: f64,
}

/// The named colours the client and the stylesheet use. A name not listed makes
/// [`parse`] fail, so a new one cannot slip past the checks unjudged.
const NAMED: [(&str, [u8; 3]); 11] = [
    ("black", [0, 0, 0]),
    ("white", [255, 255, 255]),
    ("red", [255, 0, 0]),
    ("green", [0, 128, 0]),
    ("darkgreen", [0, 100, 0]),
    ("lightgreen", [144, 238, 144]),
    ("blue", [0, 0, 255]),
    ("lightblue", [173, 216, 230]),
    ("darkgoldenrod", [184, 134, 11]),
    ("grey", [128, 128, 128]),
    ("gray", [128, 128, 128]),
];

/// Parses `#rgb`, `#rrggbb`, `rgb(r,g,b)`, `rgba(r,g,b,a)` (commas or spaces) and the
/// names in [`NAMED`].
pub fn parse(text: &str) -> Result<Rgba, String> {
    let t = text.trim().to_ascii_lowercase();
    let opaque = |[r, g, b]: [u8; 3]| Rgba {
        r: f64::from(r),
        g: f64::from(g),
        b: f64::from(b),
        a: 1.0,
    };
    if let Some(hex) = t.strip_prefix('#') {
        let digits: Vec<u8> = hex
            .chars()
            .map(|c| c.to_digit(16).map(|d| d as u8))
            .collect::<Option<_>>()
            .ok_or_else(|| format!("{text:?} is not a hex colour"))?;
        return match digits.as_slice() {
            [r, g, b] => Ok(opaque([r * 17, g * 17, b * 17])),
            [r1, r0, g1, g0, b1, b0] => Ok(opaque([r1 * 16 + r0, g1 * 16 + g0, b1 * 16 + b0])),
            _ => Err(format!("{text:?} is not #rgb or #rrggbb")),
        };
    }
    if let Some(inner) = t
        .strip_prefix("rgba(")
        .or_else(|| t.strip_prefix("rgb("))
        .and_then(|s| s.strip_suffix(')'))
    {
        let parts: Vec<f64> = inner
            .split([',', ' ', '/'])
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("{text:?} has a channel that is not a number"))?;
        return match parts.as_slice() {
            [r, g, b] => Ok(Rgba {
                r: *r,
                g: *g,
                b: *b,
                a: 1.0,
            }),
            [r, g, b, a] => Ok(Rgba {
                r: *r,
                g: *g,
                b: *b,
                a: *a,
            }),
            _ => Err(format!("{text:?} does not have 3 or 4 channels")),
        };
    }
    NAMED
        .iter()
        .find(|(name, _)| *name == t)
        .map(|(_, rgb)| opaque(*rgb))
        .ok_or_else(|| format!("{text:?}: unknown colour (add it to colour::NAMED)"))
}

impl Rgba {
    /// This colour painted over the opaque `below` (source-over, in sRGB as browsers blend).
    pub fn over(self, below: Rgba) -> Rgba {
        let mix = |top: f64, bottom: f64| self.a * top + (1.0 - self.a) * bottom;
        Rgba {
            r: mix(self.r, below.r),
            g: mix(self.g, below.g),
            b: mix(self.b, below.b),
            a: 1.0,
        }
    }

    fn linear(self) -> [f64; 3] {
        [self.r, self.g, self.b].map(|c| {
            let c = c / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        })
    }

    /// WCAG 2 relative luminance.
    pub fn luminance(self) -> f64 {
        let [r, g, b] = self.linear();
        0.2126 * r + 0.7152 * g + 0.0722 * b
    }
}

/// WCAG 2 contrast ratio of two opaque colours, 1 to 21.
pub fn contrast(a: Rgba, b: Rgba) -> f64 {
    let (la, lb) = (a.luminance(), b.luminance());
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// The ways of seeing a colour the checks judge: typical vision and the three
/// dichromacies (the complete forms, the hardest case of each).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Vision {
    Typical,
    Protanopia,
    Deuteranopia,
    Tritanopia,
}

impl Vision {
    pub const ALL: [Vision; 4] = [
        Vision::Typical,
        Vision::Protanopia,
        Vision::Deuteranopia,
        Vision::Tritanopia,
    ];

    /// Machado, Oliveira & Fernandes (2009), severity 1.0, applied to linear RGB: the
    /// standard physiologically based model (it is what Chromium's DevTools "emulate
    /// vision deficiencies" uses).
    fn matrix(self) -> [[f64; 3]; 3] {
        match self {
            Vision::Typical => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            Vision::Protanopia => [
                [0.152286, 1.052583, -0.204868],
                [0.114503, 0.786281, 0.099216],
                [-0.003882, -0.048116, 1.051998],
            ],
            Vision::Deuteranopia => [
                [0.367322, 0.860646, -0.227968],
                [0.280085, 0.672501, 0.047413],
                [-0.011820, 0.042940, 0.968881],
            ],
            Vision::Tritanopia => [
                [1.255528, -0.076749, -0.178779],
                [-0.078411, 0.930809, 0.147602],
                [0.004733, 0.691367, 0.303900],
            ],
        }
    }

    /// The colour as this vision sees it, in linear RGB clamped to the gamut.
    fn sees(self, c: Rgba) -> [f64; 3] {
        let l = c.linear();
        self.matrix()
            .map(|row| (row[0] * l[0] + row[1] * l[1] + row[2] * l[2]).clamp(0.0, 1.0))
    }
}

/// CIE L*a*b* (D65) of a linear-RGB colour.
fn lab([r, g, b]: [f64; 3]) -> [f64; 3] {
    let x = (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / 0.95047;
    let y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
    let z = (0.0193339 * r + 0.1191920 * g + 0.9503041 * b) / 1.08883;
    let f = |t: f64| {
        if t > 216.0 / 24389.0 {
            t.cbrt()
        } else {
            (24389.0 / 27.0 * t + 16.0) / 116.0
        }
    };
    let (fx, fy, fz) = (f(x), f(y), f(z));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// How different two opaque colours look to `vision`: CIEDE2000 of the simulated colours.
/// About 1 is a just-noticeable difference side by side; small shapes need far more.
pub fn difference(a: Rgba, b: Rgba, vision: Vision) -> f64 {
    ciede2000(lab(vision.sees(a)), lab(vision.sees(b)))
}

/// CIEDE2000 (Sharma, Wu & Dalal 2005), with kL = kC = kH = 1.
pub fn ciede2000([l1, a1, b1]: [f64; 3], [l2, a2, b2]: [f64; 3]) -> f64 {
    use std::f64::consts::PI;
    let deg = |r: f64| r * 180.0 / PI;
    let rad = |d: f64| d * PI / 180.0;
    let pow7 = |x: f64| x.powi(7);
    let c_bar = (a1.hypot(b1) + a2.hypot(b2)) / 2.0;
    let g = 0.5 * (1.0 - (pow7(c_bar) / (pow7(c_bar) + pow7(25.0))).sqrt());
    let (a1p, a2p) = ((1.0 + g) * a1, (1.0 + g) * a2);
    let (c1p, c2p) = (a1p.hypot(b1), a2p.hypot(b2));
    let hue = |b: f64, a: f64| {
        if a == 0.0 && b == 0.0 {
            0.0
        } else {
            deg(b.atan2(a)).rem_euclid(360.0)
        }
    };
    let (h1p, h2p) = (hue(b1, a1p), hue(b2, a2p));
    let dl = l2 - l1;
    let dc = c2p - c1p;
    let dh = if c1p * c2p == 0.0 {
        0.0
    } else if (h2p - h1p).abs() <= 180.0 {
        h2p - h1p
    } else if h2p - h1p > 180.0 {
        h2p - h1p - 360.0
    } else {
        h2p - h1p + 360.0
    };
    let dh_big = 2.0 * (c1p * c2p).sqrt() * (rad(dh) / 2.0).sin();
    let l_bar = (l1 + l2) / 2.0;
    let cp_bar = (c1p + c2p) / 2.0;
    let hp_bar = if c1p * c2p == 0.0 {
        h1p + h2p
    } else if (h1p - h2p).abs() <= 180.0 {
        (h1p + h2p) / 2.0
    } else if h1p + h2p < 360.0 {
        (h1p + h2p + 360.0) / 2.0
    } else {
        (h1p + h2p - 360.0) / 2.0
    };
    let t =
        1.0 - 0.17 * rad(hp_bar - 30.0).cos() + 0.24 * rad(2.0 * hp_bar).cos() + 0.32 * rad(3.0 * hp_bar + 6.0).cos()
            - 0.20 * rad(4.0 * hp_bar - 63.0).cos();
    let d_theta = 30.0 * (-((hp_bar - 275.0) / 25.0).powi(2)).exp();
    let rc = 2.0 * (pow7(cp_bar) / (pow7(cp_bar) + pow7(25.0))).sqrt();
    let sl = 1.0 + 0.015 * (l_bar - 50.0).powi(2) / (20.0 + (l_bar - 50.0).powi(2)).sqrt();
    let sc = 1.0 + 0.045 * cp_bar;
    let sh = 1.0 + 0.015 * cp_bar * t;
    let rt = -(rad(2.0 * d_theta)).sin() * rc;
    ((dl / sl).powi(2) + (dc / sc).powi(2) + (dh_big / sh).powi(2) + rt * (dc / sc) * (dh_big / sh)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(text: &str) -> Rgba {
        parse(text).unwrap()
    }

    #[test]
    fn parses_the_forms_the_code_writes() {
        assert_eq!(c("#EEEEEE"), c("rgb(238, 238, 238)"));
        assert_eq!(c("#fff"), c("white"));
        assert_eq!(c("rgb(95,96,98)").g, 96.0);
        assert_eq!(c("rgba(200,200,200,0.5)").a, 0.5);
        assert_eq!(c("green"), c("#008000"));
        assert!(parse("papayawhip").unwrap_err().contains("NAMED"));
        assert!(parse("#12345").is_err());
    }

    #[test]
    fn contrast_matches_wcag_reference_values() {
        assert!((contrast(c("black"), c("white")) - 21.0).abs() < 1e-9);
        assert!((contrast(c("white"), c("white")) - 1.0).abs() < 1e-9);
        // #767676 on white is the classic "just passes 4.5:1" grey.
        let grey = contrast(c("#767676"), c("white"));
        assert!((4.5..4.6).contains(&grey), "{grey}");
    }

    #[test]
    fn compositing_blends_toward_the_background() {
        let half = c("rgba(0,0,0,0.5)").over(c("white"));
        assert_eq!((half.r, half.g, half.b, half.a), (127.5, 127.5, 127.5, 1.0));
    }

    #[test]
    fn ciede2000_matches_sharma_test_data() {
        // Pairs 1, 7 and 17 of Sharma, Wu & Dalal's published table.
        for (a, b, expected) in [
            ([50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485], 2.0425),
            ([50.0, 0.0, 0.0], [50.0, -1.0, 2.0], 2.3669),
            ([50.0, 2.5, 0.0], [73.0, 25.0, -18.0], 27.1492),
        ] {
            let d = ciede2000(a, b);
            assert!((d - expected).abs() < 1e-4, "{a:?} {b:?}: {d} vs {expected}");
        }
    }

    #[test]
    fn the_simulations_lose_the_axis_they_should() {
        // Red and green: far apart for typical vision, close for protanopes and deuteranopes.
        let (red, green) = (c("#d00000"), c("#00a000"));
        assert!(difference(red, green, Vision::Typical) > 60.0);
        assert!(difference(red, green, Vision::Deuteranopia) < 15.0);
        // Blue and green stay apart for them but come closer for tritanopes.
        let (blue, green) = (c("blue"), c("green"));
        assert!(
            difference(blue, green, Vision::Tritanopia) < 0.5 * difference(blue, green, Vision::Deuteranopia),
            "tritanopia brings blue and green closer"
        );
        // Greys are the same for everyone.
        for v in Vision::ALL {
            assert!(difference(c("#777777"), c("#777777"), v) < 1e-9);
        }
    }
}
