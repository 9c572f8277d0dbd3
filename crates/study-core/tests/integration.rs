//! Every integration test of study-core in one test binary: one link, and one monomorphised,
//! optimised copy of the generic core instead of one per file (compiling those was most of the
//! test run). The files stay one concept each; run one of them with
//! `cargo test -p study-core --test integration retime::` (a module's name is its file's).

mod certificate_common;
mod common;
mod fuzz_common;

mod batch;
mod certificate;
mod cubic;
mod errors;
mod fuzz_regressions;
mod laws;
mod limits;
mod nalgebra_interop;
mod no_alloc;
mod reference_vectors;
mod retime;
mod retime_no_alloc;
mod retime_threads;
// Not `mod serde`: that name would shadow the serde crate in paths.
#[path = "serde.rs"]
mod saved_motions;
