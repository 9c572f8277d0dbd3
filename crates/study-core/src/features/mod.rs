//! Optional integrations, each in its own file: threads for batches (`std`), nalgebra
//! conversions, serde forms and saved motions (`serde`).

#[cfg(feature = "std")]
pub(crate) mod batch_threads;
pub(crate) mod nalgebra_interop;
#[cfg(feature = "serde")]
pub mod serde_forms;
