//! Reading the shipped pose files (`tests/data/*.json`) in the examples.

use serde_json::Value;
use study_core::{Displacement, Real};

/// A pose file: its description, poses (validated with `tol`) and parameters.
pub struct PoseFile<T> {
    /// What the poses are.
    #[allow(
        dead_code,
        reason = "read by some of the examples that share this module"
    )]
    pub description: String,
    /// The poses.
    pub poses: Vec<Displacement<T>>,
    /// Their parameters.
    pub params: Vec<T>,
}

/// Parse a pose file: `{"description", "params": [...], "poses": [[[4x4]], ...]}`.
pub fn parse<T: Real>(json: &str, tol: T) -> Result<PoseFile<T>, Box<dyn std::error::Error>> {
    let data: Value = serde_json::from_str(json)?;
    let num = |v: &Value| v.as_f64().map(T::from_f64).ok_or("expected a number");
    let mut poses = Vec::new();
    for (i, p) in data["poses"]
        .as_array()
        .ok_or("no poses")?
        .iter()
        .enumerate()
    {
        let mut m = [[T::ZERO; 4]; 4];
        for r in 0..4 {
            for c in 0..4 {
                m[r][c] = num(&p[r][c])?;
            }
        }
        poses.push(Displacement::from_matrix_with_tolerance(&m, tol, i)?);
    }
    let params = data["params"]
        .as_array()
        .ok_or("no params")?
        .iter()
        .map(num)
        .collect::<Result<_, _>>()?;
    Ok(PoseFile {
        description: data["description"].as_str().unwrap_or("").to_string(),
        poses,
        params,
    })
}
