//! Pictures: one grasp drawn as the paper's figures (`render_svg`), and the charts of
//! sweeps (`plot`).

pub(crate) mod plot;
pub(crate) mod render;

pub use plot::{
    disagreement_series, disagreement_svg, fc_fraction_series, fc_fraction_svg, measure_series,
    measures_svg, PaperPoint, PlotConfig, Series, ALPHA_RGB, EPSILON_RGB, PAPER_POINT, PAPER_RGB,
    REFERENCE_RGB, SIM_RGB, WRENCH_RGB,
};
pub use render::{
    clip_segment, grasp_from_csv, grasp_from_scenario, render_svg, GraspPicture, RenderConfig,
    Scene, CONE_RGB, CONTACT_RGB, INTERVAL_RGB, LINE_RGB, POLYGON_RGB, REGION_RGB, TRIMMED_RGB,
    WEDGE_ARC_STEPS,
};
