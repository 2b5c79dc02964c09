//! Colour maps: cmocean's published 256-entry tables (Thyng et al. 2016), parsed from the
//! text files copied verbatim into `crates/view/colormaps/` (see its PROVENANCE.md).
//!
//! The renderer uploads every table as one row of a 256 × [`Colormap::ALL`] RGBA8 texture
//! and looks colours up by row in the shaders, so a display choice is one integer.

use std::sync::OnceLock;

use crate::ViewError;

/// One of the colour tables the view draws with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Colormap {
    /// cmocean `deep`: seabed depth, shallow yellow to deep blue-purple.
    Deep,
    /// cmocean `topo`: blue below sea level, green-brown above.
    Topo,
    /// cmocean `thermal`: temperature-like fields and time.
    Thermal,
    /// cmocean `balance`: signed, diverging fields.
    Balance,
    /// cmocean `speed`: current speed.
    Speed,
}

impl Colormap {
    /// Every table, in texture-row order.
    pub const ALL: [Colormap; 5] = [Self::Deep, Self::Topo, Self::Thermal, Self::Balance, Self::Speed];

    /// The row of this table in the colour-map texture.
    pub fn row(self) -> u32 {
        Self::ALL.iter().position(|c| *c == self).unwrap_or(0) as u32
    }

    /// cmocean's name for the table.
    pub fn name(self) -> &'static str {
        match self {
            Self::Deep => "deep",
            Self::Topo => "topo",
            Self::Thermal => "thermal",
            Self::Balance => "balance",
            Self::Speed => "speed",
        }
    }

    /// The table named `name` (cmocean's names).
    ///
    /// ```
    /// use glider_view::Colormap;
    /// assert_eq!(Colormap::from_name("thermal").unwrap(), Colormap::Thermal);
    /// assert!(Colormap::from_name("jet").is_err());
    /// ```
    pub fn from_name(name: &str) -> Result<Self, ViewError> {
        Self::ALL
            .into_iter()
            .find(|c| c.name() == name)
            .ok_or_else(|| ViewError::UnknownColormap(name.to_owned()))
    }

    fn source(self) -> &'static str {
        match self {
            Self::Deep => include_str!("../colormaps/deep-rgb.txt"),
            Self::Topo => include_str!("../colormaps/topo-rgb.txt"),
            Self::Thermal => include_str!("../colormaps/thermal-rgb.txt"),
            Self::Balance => include_str!("../colormaps/balance-rgb.txt"),
            Self::Speed => include_str!("../colormaps/speed-rgb.txt"),
        }
    }

    /// The 256 entries as 8-bit sRGB triples (the published values rounded).
    pub fn table(self) -> Vec<[u8; 3]> {
        self.source()
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|line| {
                let mut rgb = [0u8; 3];
                for (slot, word) in rgb.iter_mut().zip(line.split_whitespace()) {
                    let v: f64 = word.parse().unwrap_or(0.0);
                    *slot = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
                }
                rgb
            })
            .collect()
    }

    /// The colour at `s` in [0, 1] (clamped), nearest entry: what the shaders compute.
    pub fn at(self, s: f32) -> [u8; 3] {
        // Parsed once: tracks and glyphs look colours up per vertex.
        static TABLES: OnceLock<Vec<Vec<[u8; 3]>>> = OnceLock::new();
        let tables = TABLES.get_or_init(|| Self::ALL.iter().map(|c| c.table()).collect());
        let table = &tables[self.row() as usize];
        let i = (s.clamp(0.0, 1.0) * 255.0).round() as usize;
        table[i.min(table.len() - 1)]
    }
}

/// The colour-map texture: 256 texels per row, one row per [`Colormap::ALL`] entry, RGBA8.
pub fn texture_bytes() -> Vec<u8> {
    let mut bytes = Vec::with_capacity(256 * 4 * Colormap::ALL.len());
    for map in Colormap::ALL {
        for [r, g, b] in map.table() {
            bytes.extend_from_slice(&[r, g, b, 255]);
        }
    }
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_has_256_entries_from_the_published_file() {
        for map in Colormap::ALL {
            assert_eq!(map.table().len(), 256, "{}", map.name());
        }
        // First line of cmocean's deep-rgb.txt: 0.99284 0.99437 0.80014.
        assert_eq!(Colormap::Deep.table()[0], [253, 254, 204]);
        assert_eq!(texture_bytes().len(), 256 * 4 * 5);
    }

    #[test]
    fn balance_is_diverging_and_light_in_the_middle() {
        let t = Colormap::Balance.table();
        let lum = |c: [u8; 3]| c.iter().map(|&v| v as u32).sum::<u32>();
        assert!(lum(t[128]) > lum(t[0]) && lum(t[128]) > lum(t[255]));
        assert!(t[0][2] > t[0][0], "the low end is blue");
        assert!(t[255][0] > t[255][2], "the high end is red");
    }
}
