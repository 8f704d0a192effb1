//! SVG maps over altitude × speed: Level maps and contour maps with the Level
//! boundaries drawn and labelled. Pure functions from grid data to SVG text.

/// The grid a map is drawn over: altitudes (rows) and speeds (columns), both ascending.
#[derive(Debug, Clone)]
pub struct MapGrid {
    /// Altitudes of the rows, m.
    pub alt_m: Vec<f64>,
    /// Speeds of the columns, in the unit the user gave (see `speed_label`).
    pub speed: Vec<f64>,
    /// Axis label for the speed, with its unit: "TAS, m/s", "Mach", "CAS, kt".
    pub speed_label: String,
}

/// What is known at one grid point (row-major: index = i_alt * n_speed + i_speed).
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Trimmed; the Level (1, 2, 3, or 4 = worse than Level 3), or `None` when the
    /// quantity or mode does not exist at this point; `label` names a non-classical
    /// regime shown instead of a Level (e.g. "roll_spiral"), else None.
    Trimmed {
        /// Level 1..=4, or None.
        level: Option<u8>,
        /// A regime name drawn over the cell instead of a Level, if any.
        regime: Option<String>,
    },
    /// Did not trim; the reason class, e.g. "saturated: elevator", "no equilibrium",
    /// "alpha limit", "thrust". Never coloured with a Level.
    Untrimmed {
        /// Short reason shown in the legend.
        reason: String,
    },
}

/// One contour boundary: a value of the mapped quantity where a Level changes,
/// with its label ("Level 1 min 0.35").
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    /// The value, in the quantity's unit.
    pub value: f64,
    /// Label drawn on the line.
    pub label: String,
}

// TEMPORARY placeholders until the renderer lands (same signatures).
/// A Level map over altitude × speed.
pub fn level_map_svg(_grid: &MapGrid, title: &str, _cells: &[Cell]) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><title>{title}</title></svg>"
    )
}
/// A contour map of a quantity with Level boundaries.
pub fn contour_map_svg(
    _grid: &MapGrid,
    title: &str,
    _quantity_label: &str,
    _values: &[Option<f64>],
    _cells: &[Cell],
    _boundaries: &[Boundary],
) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><title>{title}</title></svg>"
    )
}
