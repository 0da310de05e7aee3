//! The grasps a campaign evaluates: one random stream per grasp (`GraspRng`,
//! `StreamKey`), contacts uniform by arc length, and the agreement study's families of
//! polygons.

pub(crate) mod families;
pub(crate) mod random;
pub(crate) mod rng;

pub use families::{Family, LATTICE_HALF_ANGLES_DEG};
pub use random::{random_contact, random_grasp, random_grasp_keyed};
pub use rng::{GraspRng, StreamKey};
