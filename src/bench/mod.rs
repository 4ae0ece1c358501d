//! The benchmark suite behind `carcase bench`: data sets × methods from a TOML file, each
//! run in a child process under a time limit, evaluated against the ground truth, and
//! reported as Markdown, CSV, JSON, SVG plots and PNG pictures.
//!
//! Flow: [`Suite::parse`] → [`run_suite`] (→ [`Dataset::materialize`], child runs,
//! [`crate::eval::evaluate`], [`render`]) → [`write_all`].

mod child;
mod csv;
mod dataset;
mod fit;
mod growth;
mod markdown;
mod output;
mod record;
mod render;
mod run;
mod spec;
mod svg;
mod versus;

pub use child::{last_error, run_limited, Exit, Outcome};
pub use csv::csv;
pub use dataset::{cgal_data_root, shape_mesh, Dataset, DatasetError};
pub use fit::{loglog_slope, PowerFit};
pub use growth::growth_section;
pub use markdown::{best_cells, columns, report, table, Better, Column, RunFacts};
pub use output::{metric_bars, time_series, write_all, write_atomic};
pub use record::{Row, Status};
pub use render::{render, write_png, Image};
pub use run::{algorithm, job_args, run_suite, Event, Observer, Quiet, RunError, RunOptions};
pub use spec::{
    criterion_name, DatasetSpec, MeshRef, MethodKind, MethodSpec, Sample, Shape, Source, SpecError,
    Suite,
};
pub use svg::{bar_chart, escape, loglog_chart, Bars};
pub use versus::versus_section;
