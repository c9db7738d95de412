//! Sides of a structured grid and what physically sits on each.

/// One of the four sides of a 2-D structured grid.
///
/// `West`/`East` are the x (or r) minimum/maximum, `South`/`North` the z
/// minimum (bottom, distributor) / maximum (top, freeboard outlet).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    West,
    East,
    South,
    North,
}

impl Side {
    /// All four sides, in the order west, east, south, north.
    pub const ALL: [Side; 4] = [Side::West, Side::East, Side::South, Side::North];

    /// Position of the side in [`Side::ALL`].
    pub fn index(self) -> usize {
        match self {
            Side::West => 0,
            Side::East => 1,
            Side::South => 2,
            Side::North => 3,
        }
    }
}

/// What is physically at a side of the domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BoundaryKind {
    /// A solid (grounded, for electrostatics) wall.
    Wall,
    /// Gas inlet (distributor); impermeable for solids.
    Inlet,
    /// Fixed-pressure outlet.
    Outlet,
    /// Symmetry axis r = 0 of an axisymmetric grid (west side only).
    Axis,
    /// Mirror symmetry plane.
    Symmetry,
}

/// The boundary kind on each side of a grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Boundaries {
    pub west: BoundaryKind,
    pub east: BoundaryKind,
    pub south: BoundaryKind,
    pub north: BoundaryKind,
}

impl Boundaries {
    /// Walls on every side (a closed box: scenes B, C, D).
    pub fn closed_box() -> Self {
        Self {
            west: BoundaryKind::Wall,
            east: BoundaryKind::Wall,
            south: BoundaryKind::Wall,
            north: BoundaryKind::Wall,
        }
    }

    /// A fluidized-bed column: walls left and right, inlet at the bottom,
    /// outlet at the top (planar slab of a column).
    pub fn column() -> Self {
        Self {
            west: BoundaryKind::Wall,
            east: BoundaryKind::Wall,
            south: BoundaryKind::Inlet,
            north: BoundaryKind::Outlet,
        }
    }

    /// An axisymmetric column: axis at r = 0, wall at r = R, inlet below, outlet above.
    pub fn axisymmetric_column() -> Self {
        Self {
            west: BoundaryKind::Axis,
            ..Self::column()
        }
    }

    /// The kind on one side.
    pub fn get(&self, side: Side) -> BoundaryKind {
        match side {
            Side::West => self.west,
            Side::East => self.east,
            Side::South => self.south,
            Side::North => self.north,
        }
    }
}
