//! The weights file: both networks as JSON with a format name and version, written atomically.

use std::io::Write;
use std::path::Path;

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::config::LearnerConfig;
use crate::net::{Activation, Actor, Critic};

pub const FORMAT: &str = "pendubot-adhdp weights";
pub const VERSION: u32 = 1;

#[derive(Debug, thiserror::Error)]
pub enum WeightsError {
    #[error("cannot read weights file {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("cannot write weights file {path}: {source}")]
    Write { path: String, source: std::io::Error },
    #[error("weights file {path} is not valid JSON of this format: {message}")]
    Parse { path: String, message: String },
    #[error("weights file has format '{0}', expected '{FORMAT}'")]
    Format(String),
    #[error("weights file has version {0}; this build reads version {VERSION}")]
    Version(u32),
    #[error("weights file does not fit this learner: {0}")]
    Mismatch(String),
}

/// One network layer as nested lists (rows), readable and independent of the hidden size.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActorWeights {
    /// n_hidden rows of 4 input weights.
    pub w1: Vec<Vec<f64>>,
    pub b1: Vec<f64>,
    pub w2: Vec<f64>,
    pub b2: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriticWeights {
    /// n_hidden rows of 5 input weights (x, then u).
    pub v1: Vec<Vec<f64>>,
    pub c1: Vec<f64>,
    pub v2: Vec<f64>,
    pub c2: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightsFile {
    pub format: String,
    pub version: u32,
    pub n_hidden: usize,
    pub activation: Activation,
    pub biases: bool,
    /// The input scaling the weights were trained with (rad, rad/s).
    pub input_scale: [f64; 4],
    /// Trials completed with these weights (information only).
    pub trials: u32,
    pub actor: ActorWeights,
    pub critic: CriticWeights,
}

fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R).map(|i| (0..C).map(|k| m[(i, k)]).collect()).collect()
}

fn matrix<const R: usize, const C: usize>(name: &str, rows: &[Vec<f64>]) -> Result<SMatrix<f64, R, C>, WeightsError> {
    if rows.len() != R || rows.iter().any(|r| r.len() != C) {
        return Err(WeightsError::Mismatch(format!("{name} must be {R} x {C}")));
    }
    Ok(SMatrix::from_fn(|i, k| rows[i][k]))
}

fn vector<const R: usize>(name: &str, v: &[f64]) -> Result<SVector<f64, R>, WeightsError> {
    if v.len() != R {
        return Err(WeightsError::Mismatch(format!("{name} must have {R} entries, not {}", v.len())));
    }
    Ok(SVector::from_fn(|i, _| v[i]))
}

impl WeightsFile {
    pub fn from_nets<const N: usize>(cfg: &LearnerConfig, actor: &Actor<N>, critic: &Critic<N>, trials: u32) -> Self {
        Self {
            format: FORMAT.into(),
            version: VERSION,
            n_hidden: N,
            activation: cfg.activation,
            biases: cfg.biases,
            input_scale: cfg.input_scale.0,
            trials,
            actor: ActorWeights {
                w1: rows(&actor.w1),
                b1: actor.b1.iter().copied().collect(),
                w2: actor.w2.iter().copied().collect(),
                b2: actor.b2,
            },
            critic: CriticWeights {
                v1: rows(&critic.v1),
                c1: critic.c1.iter().copied().collect(),
                v2: critic.v2.iter().copied().collect(),
                c2: critic.c2,
            },
        }
    }

    /// The networks, if the file fits a learner with this config.
    pub fn to_nets<const N: usize>(&self, cfg: &LearnerConfig) -> Result<(Actor<N>, Critic<N>), WeightsError> {
        if self.format != FORMAT {
            return Err(WeightsError::Format(self.format.clone()));
        }
        if self.version != VERSION {
            return Err(WeightsError::Version(self.version));
        }
        if self.n_hidden != N {
            return Err(WeightsError::Mismatch(format!("the file has n_hidden = {}, the learner {N}", self.n_hidden)));
        }
        if self.activation != cfg.activation || self.biases != cfg.biases || self.input_scale != cfg.input_scale.0 {
            return Err(WeightsError::Mismatch(format!(
                "the file was trained with activation {:?}, biases {}, input_scale {:?}; the learner has {:?}, {}, {:?}",
                self.activation, self.biases, self.input_scale, cfg.activation, cfg.biases, cfg.input_scale
            )));
        }
        let a = &self.actor;
        let c = &self.critic;
        let actor = Actor {
            w1: matrix("actor.w1", &a.w1)?,
            b1: vector("actor.b1", &a.b1)?,
            w2: vector("actor.w2", &a.w2)?,
            b2: a.b2,
        };
        let critic = Critic {
            v1: matrix("critic.v1", &c.v1)?,
            c1: vector("critic.c1", &c.c1)?,
            v2: vector("critic.v2", &c.v2)?,
            c2: c.c2,
        };
        if !actor.is_finite() || !critic.is_finite() {
            return Err(WeightsError::Mismatch("it holds non-finite weights".into()));
        }
        Ok((actor, critic))
    }

    pub fn parse(path: &str, text: &str) -> Result<Self, WeightsError> {
        serde_json::from_str(text).map_err(|e| WeightsError::Parse { path: path.into(), message: e.to_string() })
    }

    pub fn load(path: &Path) -> Result<Self, WeightsError> {
        let p = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| WeightsError::Read { path: p.clone(), source })?;
        Self::parse(&p, &text)
    }

    /// Writes the file atomically: a temporary file in the same directory, flushed to disk, then
    /// renamed over the target, so a crash leaves either the old or the new complete file.
    pub fn save(&self, path: &Path) -> Result<(), WeightsError> {
        let p = path.display().to_string();
        let err = |source| WeightsError::Write { path: p.clone(), source };
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let mut tmp = tempfile::Builder::new().prefix(".weights-").suffix(".tmp").tempfile_in(dir).map_err(err)?;
        let json = serde_json::to_string_pretty(self).expect("weights serialize");
        tmp.write_all(json.as_bytes()).map_err(err)?;
        tmp.write_all(b"\n").map_err(err)?;
        tmp.as_file().sync_all().map_err(err)?;
        tmp.persist(path).map_err(|e| err(e.error))?;
        // Make the rename itself durable.
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}
