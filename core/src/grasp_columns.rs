//! Many grasps stored as columns (structure of arrays), the input of the batch path's
//! column form [`crate::paper_verdicts_columns`].

use nalgebra::{Point2, Vector2};

use crate::{Contact, Friction, Grasp};

/// Grasps stored column by column: for each finger `f`, the contact points' `x` and `y`
/// and the normals' `nx` and `ny` of every grasp, and the friction, either one for the
/// whole set or one per grasp.
///
/// ```text
/// grasp i = ( (x[f][i], y[f][i]), (nx[f][i], ny[f][i]) ) for f = 0, 1, 2,  friction(i)
/// ```
///
/// The doubles are stored exactly as given (a normal is never renormalised), so that
/// [`GraspColumns::grasp`] gives back each grasp pushed, bit for bit, and the batch path
/// reads eight grasps' numbers with one load per column. The friction is stored once
/// while every grasp pushed has the same one (what `sample` and sweeps produce); the
/// first grasp with another friction turns the set into one friction per grasp (what
/// a table of analysed rows needs), which costs two more columns to read.
///
/// Edge cases: an empty set is valid (its verdicts are the empty list). Contacts are
/// taken as they are, as [`Grasp`] takes them: give contacts built by [`Contact::new`]
/// or a polygon (unit normals).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{Contact, Friction, Grasp, GraspColumns};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let g = Grasp::new([c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, 2.6, 0.0, -1.0)], f);
/// let mut set = GraspColumns::from_grasps(&[g, g]);
/// assert_eq!((set.len(), set.one_friction()), (2, Some(f)));
/// assert_eq!(set.x(1), &[4.5, 4.5]);
/// assert_eq!(set.grasp(1), Some(g));
/// assert_eq!(set.grasp(2), None);
/// let wide = g.with_friction(Friction::from_half_angle_deg(30.0).unwrap());
/// set.push(&wide);
/// assert_eq!((set.len(), set.one_friction()), (3, None));
/// assert_eq!(set.grasp(2), Some(wide));
/// assert_eq!(set.grasp(0), Some(g));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GraspColumns {
    x: [Vec<f64>; 3],
    y: [Vec<f64>; 3],
    nx: [Vec<f64>; 3],
    ny: [Vec<f64>; 3],
    friction: Frictions,
}

/// The friction of a set: none yet (empty), one for all, or one per grasp (with its
/// sines and cosines as columns, for the lanes).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) enum Frictions {
    #[default]
    Unset,
    One(Friction),
    Each {
        friction: Vec<Friction>,
        sin: Vec<f64>,
        cos: Vec<f64>,
    },
}

impl GraspColumns {
    /// An empty set whose grasps will all have `friction` (room for `capacity` grasps).
    ///
    /// ```
    /// use trigrasp_core::{Friction, GraspColumns};
    /// let f = Friction::from_half_angle_deg(10.0).unwrap();
    /// let set = GraspColumns::with_friction(f, 1000);
    /// assert_eq!((set.len(), set.one_friction()), (0, Some(f)));
    /// ```
    pub fn with_friction(friction: Friction, capacity: usize) -> Self {
        let column = || [(); 3].map(|_| Vec::with_capacity(capacity));
        Self {
            x: column(),
            y: column(),
            nx: column(),
            ny: column(),
            friction: Frictions::One(friction),
        }
    }

    /// The set of `grasps`, in order (one friction if they all have the same).
    pub fn from_grasps(grasps: &[Grasp]) -> Self {
        let mut set = Self::default();
        for column in [&mut set.x, &mut set.y, &mut set.nx, &mut set.ny] {
            column
                .iter_mut()
                .for_each(|c| c.reserve_exact(grasps.len()));
        }
        grasps.iter().for_each(|g| set.push(g));
        set
    }

    /// Appends one grasp.
    #[inline]
    pub fn push(&mut self, grasp: &Grasp) {
        self.push_friction(grasp.friction);
        self.push_contacts(&grasp.contacts);
    }

    /// Appends the contacts of one grasp (its friction was pushed just before).
    #[inline]
    fn push_contacts(&mut self, contacts: &[Contact; 3]) {
        for (f, c) in contacts.iter().enumerate() {
            self.x[f].push(c.point.x);
            self.y[f].push(c.point.y);
            self.nx[f].push(c.normal.x);
            self.ny[f].push(c.normal.y);
        }
    }

    /// Makes `f` the friction of the next grasp (the contacts follow).
    fn push_friction(&mut self, f: Friction) {
        let n = self.len();
        match &mut self.friction {
            Frictions::Unset => self.friction = Frictions::One(f),
            Frictions::One(one) if n == 0 => *one = f,
            Frictions::One(one) if *one == f => {}
            Frictions::One(one) => {
                let (s, c) = one.sin_cos();
                let mut friction = Vec::with_capacity(self.x[0].capacity());
                friction.resize(n, *one);
                let (sin, cos) = (vec![s; n], vec![c; n]);
                self.friction = Frictions::Each { friction, sin, cos };
                self.push_friction(f);
            }
            Frictions::Each { friction, sin, cos } => {
                let (s, c) = f.sin_cos();
                friction.push(f);
                sin.push(s);
                cos.push(c);
            }
        }
    }

    /// Removes every grasp, keeping the room (and the one friction, if there is one).
    pub fn clear(&mut self) {
        for column in [&mut self.x, &mut self.y, &mut self.nx, &mut self.ny] {
            column.iter_mut().for_each(Vec::clear);
        }
        if let Frictions::Each { friction, .. } = &self.friction {
            self.friction = friction
                .first()
                .map_or(Frictions::Unset, |&f| Frictions::One(f));
        }
    }

    /// How many grasps.
    pub fn len(&self) -> usize {
        self.x[0].len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Grasp `i` exactly as pushed (`None` past the end).
    pub fn grasp(&self, i: usize) -> Option<Grasp> {
        (i < self.len()).then(|| self.grasp_at(i))
    }

    /// Grasp `i < len` (the batch path's scalar fallback).
    #[inline]
    pub(crate) fn grasp_at(&self, i: usize) -> Grasp {
        let c = |f: usize| Contact {
            point: Point2::new(self.x[f][i], self.y[f][i]),
            normal: Vector2::new(self.nx[f][i], self.ny[f][i]),
        };
        Grasp::new([c(0), c(1), c(2)], self.friction_at(i))
    }

    /// The friction of grasp `i < len`.
    #[inline]
    fn friction_at(&self, i: usize) -> Friction {
        match &self.friction {
            Frictions::One(f) => *f,
            Frictions::Each { friction, .. } => friction[i],
            // No grasp without a friction.
            Frictions::Unset => unreachable!("a grasp was pushed without a friction"),
        }
    }

    /// The friction of every grasp, if they all have the same one (`None` when they do
    /// not, or when the set is empty and was not given one).
    pub fn one_friction(&self) -> Option<Friction> {
        match self.friction {
            Frictions::One(f) => Some(f),
            _ => None,
        }
    }

    /// The contact points' x of finger `f` (0, 1 or 2; any other gives the empty slice).
    pub fn x(&self, f: usize) -> &[f64] {
        self.x.get(f).map_or(&[], Vec::as_slice)
    }

    /// The contact points' y of finger `f`, as [`GraspColumns::x`].
    pub fn y(&self, f: usize) -> &[f64] {
        self.y.get(f).map_or(&[], Vec::as_slice)
    }

    /// The normals' x of finger `f`, as [`GraspColumns::x`].
    pub fn nx(&self, f: usize) -> &[f64] {
        self.nx.get(f).map_or(&[], Vec::as_slice)
    }

    /// The normals' y of finger `f`, as [`GraspColumns::x`].
    pub fn ny(&self, f: usize) -> &[f64] {
        self.ny.get(f).map_or(&[], Vec::as_slice)
    }

    /// The columns, for the batch path's lanes.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    pub(crate) fn columns(
        &self,
    ) -> (
        &[Vec<f64>; 3],
        &[Vec<f64>; 3],
        &[Vec<f64>; 3],
        &[Vec<f64>; 3],
    ) {
        (&self.x, &self.y, &self.nx, &self.ny)
    }

    /// The friction storage, for the batch path's lanes.
    #[inline(always)]
    pub(crate) fn frictions(&self) -> &Frictions {
        &self.friction
    }
}
