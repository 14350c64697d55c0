//! The weights file: what a learner has learned, as JSON with a format name and version, written
//! atomically. Version 2 names the algorithm and holds either its networks (adhdp, hdp) or its
//! linear model and design (model_lqr); version 1 files (ADHDP networks, before algorithms were
//! named) are read as adhdp.

use std::io::Write;
use std::path::Path;

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::choice::Choice;
use crate::config::{Algorithm, LearnerConfig};
use crate::net::{Activation, Actor, Critic, ModelNet, Net};

pub const FORMAT: &str = "pendubot-adhdp weights";
pub const VERSION: u32 = 2;
/// What a file records as its writer: the project and its one version (the cargo workspace's).
pub const WRITER: &str = concat!("pendubot-adhdp ", env!("CARGO_PKG_VERSION"));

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
    #[error("weights file has version {0}; this build reads versions 1 and {VERSION}")]
    Version(u32),
    #[error(
        "weights file holds a {file} learner, this learner is {learner}: set algorithm = {file} to load it, or give \
         a file of {learner}"
    )]
    Algorithm { file: &'static str, learner: &'static str },
    #[error("weights file does not fit this learner: {0}")]
    Mismatch(String),
}

/// How an array of a network stands in the weights file: a matrix as its rows, a vector as a list,
/// a number as itself; read back checked against the network's size, under its name in the file.
trait FileForm<T>: Sized {
    fn of(value: &T) -> Self;
    fn read(&self, name: &str) -> Result<T, WeightsError>;
}

impl<const R: usize, const C: usize> FileForm<SMatrix<f64, R, C>> for Vec<Vec<f64>> {
    fn of(m: &SMatrix<f64, R, C>) -> Self {
        rows(m)
    }

    fn read(&self, name: &str) -> Result<SMatrix<f64, R, C>, WeightsError> {
        matrix(name, self)
    }
}

impl<const R: usize> FileForm<SVector<f64, R>> for Vec<f64> {
    fn of(v: &SVector<f64, R>) -> Self {
        v.iter().copied().collect()
    }

    fn read(&self, name: &str) -> Result<SVector<f64, R>, WeightsError> {
        vector(name, self)
    }
}

impl FileForm<f64> for f64 {
    fn of(x: &f64) -> Self {
        *x
    }

    fn read(&self, _name: &str) -> Result<f64, WeightsError> {
        Ok(*self)
    }
}

/// The file form of a network of one hidden layer ([`Net`], [`ModelNet`]), under the names its
/// file has for the hidden layer's weights and biases and the output layer's: nested lists
/// (rows), readable and independent of the hidden size. The output layer's forms follow the
/// network's outputs: a list and a number for one, rows and a list for several.
macro_rules! net_weights {
    ($(#[$doc:meta])* $name:ident, $file:literal, [$($generics:tt)*] $net:ty = $make:path:
        $w1:ident, $b1:ident, $w2:ident: $w2_form:ty, $b2:ident: $b2_form:ty) => {
        $(#[$doc])*
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            /// n_hidden rows of input weights.
            pub $w1: Vec<Vec<f64>>,
            pub $b1: Vec<f64>,
            pub $w2: $w2_form,
            pub $b2: $b2_form,
        }

        impl $name {
            fn of<$($generics)*>(net: &$net) -> Self {
                Self {
                    $w1: FileForm::of(&net.w1),
                    $b1: FileForm::of(&net.b1),
                    $w2: FileForm::of(&net.w2),
                    $b2: FileForm::of(&net.b2),
                }
            }

            fn to_net<$($generics)*>(&self) -> Result<$net, WeightsError> {
                let name = |field: &str| format!("{}.{field}", $file);
                let net = $make(
                    self.$w1.read(&name(stringify!($w1)))?,
                    self.$b1.read(&name(stringify!($b1)))?,
                    self.$w2.read(&name(stringify!($w2)))?,
                    self.$b2.read(&name(stringify!($b2)))?,
                );
                finite(net.is_finite())?;
                Ok(net)
            }
        }
    };
}

net_weights! {
    /// The action network: rows of 4 input weights.
    ActorWeights, "actor", [const N: usize, const I: usize, O] Net<N, I, O> = Net::new: w1, b1, w2: Vec<f64>, b2: f64
}

net_weights! {
    /// The critic network: rows of 5 input weights for adhdp's critic (x, then u), 4 for hdp's (x).
    CriticWeights, "critic", [const N: usize, const I: usize, O] Net<N, I, O> = Net::new: v1, c1, v2: Vec<f64>, c2: f64
}

net_weights! {
    /// HDP's model network: n_hidden rows of 5 input weights (x, then tau / tau_max), and 4 rows
    /// (one per state) of n_hidden output weights.
    ModelWeights, "model", [const N: usize] ModelNet<N> = ModelNet::new: w1, b1, w2: Vec<Vec<f64>>, b2: Vec<f64>
}

/// The networks of adhdp and hdp, with what they were trained with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Networks {
    pub n_hidden: usize,
    pub activation: Activation,
    pub biases: bool,
    /// The input scaling the weights were trained with (rad, rad/s).
    pub input_scale: [f64; 4],
    pub actor: ActorWeights,
    pub critic: CriticWeights,
    /// hdp only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelWeights>,
}

/// A fitted linear model x(t+1) = A x(t) + B tau(t) and its LQR, as `model_lqr` uses it, for n
/// states and m actuators.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignRows {
    /// n rows of n.
    pub a: Vec<Vec<f64>>,
    /// B (n x m) row by row: with one actuator, its column of n entries.
    pub b: Vec<f64>,
    /// The Riccati solution X (cost-to-go x'Xx), n rows of n.
    pub x: Vec<Vec<f64>>,
    /// The gain K (m x n, tau = -Kx before the actuators' limits) row by row: with one actuator,
    /// its row of n entries.
    pub k: Vec<f64>,
}

/// What `model_lqr` has learned: its least-squares statistics and the design in use.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearModelState {
    /// Transitions taken in.
    pub transitions: u64,
    /// The weighted sums of phi phi' ((n + m) x (n + m)) and phi x(t+1)' ((n + m) x n),
    /// phi = (x(t), tau(t)), for n states and m actuators (the pendubot: 5 x 5 and 5 x 4).
    pub info: Vec<Vec<f64>>,
    pub cross: Vec<Vec<f64>>,
    /// The model and gain in use; absent before the first good design.
    pub design: Option<DesignRows>,
    /// The cost the design was made for: the diagonal of Q (the pendubot: lqr_q1 ... lqr_dq2)
    /// and lqr_r.
    pub lqr_weights: Vec<f64>,
    pub lqr_r: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightsFile {
    pub format: String,
    pub version: u32,
    /// The program that wrote the file ([`WRITER`]; information only: a file of any writer is
    /// read, and files written before it was recorded have none).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub writer: String,
    pub algorithm: Algorithm,
    /// Trials completed with these weights (information only).
    pub trials: u32,
    /// The actor was settled when saved (`settle_steps`): it trains again after its next failure.
    #[serde(default)]
    pub settled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub networks: Option<Networks>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_model: Option<LinearModelState>,
}

/// Version 1: the ADHDP networks at the top level.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WeightsFileV1 {
    format: String,
    version: u32,
    n_hidden: usize,
    activation: Activation,
    biases: bool,
    input_scale: [f64; 4],
    trials: u32,
    actor: ActorWeights,
    critic: CriticWeights,
}

impl From<WeightsFileV1> for WeightsFile {
    fn from(v1: WeightsFileV1) -> Self {
        let networks = Networks {
            n_hidden: v1.n_hidden,
            activation: v1.activation,
            biases: v1.biases,
            input_scale: v1.input_scale,
            actor: v1.actor,
            critic: v1.critic,
            model: None,
        };
        Self {
            format: v1.format,
            version: v1.version,
            writer: String::new(),
            algorithm: Algorithm::Adhdp,
            trials: v1.trials,
            settled: false,
            networks: Some(networks),
            linear_model: None,
        }
    }
}

/// A matrix as rows, of any size, fixed or dynamic.
pub(crate) fn rows<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|k| m[(i, k)]).collect()).collect()
}

/// Whether `rows` are `r` rows of `c` entries, or a message naming the matrix.
fn shaped(name: &str, rows: &[Vec<f64>], r: usize, c: usize) -> Result<(), WeightsError> {
    if rows.len() != r || rows.iter().any(|row| row.len() != c) {
        return Err(WeightsError::Mismatch(format!("{name} must be {r} x {c}")));
    }
    Ok(())
}

pub(crate) fn matrix<const R: usize, const C: usize>(
    name: &str,
    rows: &[Vec<f64>],
) -> Result<SMatrix<f64, R, C>, WeightsError> {
    shaped(name, rows, R, C)?;
    Ok(SMatrix::from_fn(|i, k| rows[i][k]))
}

pub(crate) fn vector<const R: usize>(name: &str, v: &[f64]) -> Result<SVector<f64, R>, WeightsError> {
    if v.len() != R {
        return Err(WeightsError::Mismatch(format!("{name} must have {R} entries, not {}", v.len())));
    }
    Ok(SVector::from_fn(|i, _| v[i]))
}

/// A matrix of `r` x `c` from its rows, or a message naming it.
pub(crate) fn dynamic_matrix(
    name: &str,
    rows: &[Vec<f64>],
    r: usize,
    c: usize,
) -> Result<nalgebra::DMatrix<f64>, WeightsError> {
    shaped(name, rows, r, c)?;
    Ok(nalgebra::DMatrix::from_fn(r, c, |i, k| rows[i][k]))
}

/// A matrix of `r` x `c` from its entries row by row, or a message naming it.
pub(crate) fn flat_matrix(name: &str, v: &[f64], r: usize, c: usize) -> Result<nalgebra::DMatrix<f64>, WeightsError> {
    if v.len() != r * c {
        return Err(WeightsError::Mismatch(format!("{name} must have {} entries ({r} x {c}), not {}", r * c, v.len())));
    }
    Ok(nalgebra::DMatrix::from_row_slice(r, c, v))
}

pub(crate) fn finite(all_finite: bool) -> Result<(), WeightsError> {
    if all_finite { Ok(()) } else { Err(WeightsError::Mismatch("it holds non-finite weights".into())) }
}

impl WeightsFile {
    fn new(algorithm: Algorithm, trials: u32, settled: bool) -> Self {
        Self {
            format: FORMAT.into(),
            version: VERSION,
            writer: WRITER.into(),
            algorithm,
            trials,
            settled,
            networks: None,
            linear_model: None,
        }
    }

    /// An adhdp or hdp learner's networks (`model` is hdp's model network).
    pub fn from_nets<const N: usize, const I: usize>(
        cfg: &LearnerConfig,
        actor: &Actor<N>,
        critic: &Critic<N, I>,
        model: Option<&ModelNet<N>>,
        trials: u32,
        settled: bool,
    ) -> Self {
        let networks = Networks {
            n_hidden: N,
            activation: cfg.activation,
            biases: cfg.biases,
            input_scale: cfg.input_scale.0,
            actor: ActorWeights::of(actor),
            critic: CriticWeights::of(critic),
            model: model.map(ModelWeights::of),
        };
        Self { networks: Some(networks), ..Self::new(cfg.algorithm, trials, settled) }
    }

    /// A model_lqr learner's state.
    pub fn linear_model(trials: u32, state: LinearModelState) -> Self {
        Self { linear_model: Some(state), ..Self::new(Algorithm::ModelLqr, trials, false) }
    }

    /// Refuses a file of another format, version or algorithm than `cfg`'s.
    pub(crate) fn check(&self, cfg: &LearnerConfig) -> Result<(), WeightsError> {
        if self.format != FORMAT {
            return Err(WeightsError::Format(self.format.clone()));
        }
        if !(1..=VERSION).contains(&self.version) {
            return Err(WeightsError::Version(self.version));
        }
        if self.algorithm != cfg.algorithm {
            return Err(WeightsError::Algorithm { file: self.algorithm.name(), learner: cfg.algorithm.name() });
        }
        Ok(())
    }

    /// The networks of an adhdp or hdp file, if it fits a learner with this config.
    fn networks_for<const N: usize>(&self, cfg: &LearnerConfig) -> Result<&Networks, WeightsError> {
        self.check(cfg)?;
        let nets = self.networks.as_ref().ok_or(WeightsError::Mismatch("it holds no networks".into()))?;
        if nets.n_hidden != N {
            return Err(WeightsError::Mismatch(format!("the file has n_hidden = {}, the learner {N}", nets.n_hidden)));
        }
        if nets.activation != cfg.activation || nets.biases != cfg.biases || nets.input_scale != cfg.input_scale.0 {
            return Err(WeightsError::Mismatch(format!(
                "the file was trained with activation {:?}, biases {}, input_scale {:?}; the learner has {:?}, {}, {:?}",
                nets.activation, nets.biases, nets.input_scale, cfg.activation, cfg.biases, cfg.input_scale
            )));
        }
        Ok(nets)
    }

    /// An adhdp learner's networks, if the file fits a learner with this config.
    pub fn to_nets<const N: usize>(&self, cfg: &LearnerConfig) -> Result<(Actor<N>, Critic<N>), WeightsError> {
        let nets = self.networks_for::<N>(cfg)?;
        Ok((nets.actor.to_net()?, nets.critic.to_net()?))
    }

    /// An hdp learner's networks: actor, state critic and model network.
    pub fn to_hdp_nets<const N: usize>(
        &self,
        cfg: &LearnerConfig,
    ) -> Result<(Actor<N>, Critic<N, 4>, ModelNet<N>), WeightsError> {
        let nets = self.networks_for::<N>(cfg)?;
        let model = nets.model.as_ref().ok_or(WeightsError::Mismatch("it holds no model network".into()))?;
        Ok((nets.actor.to_net()?, nets.critic.to_net()?, model.to_net()?))
    }

    pub fn parse(path: &str, text: &str) -> Result<Self, WeightsError> {
        let parse_error = |e: serde_json::Error| WeightsError::Parse { path: path.into(), message: e.to_string() };
        let value: serde_json::Value = serde_json::from_str(text).map_err(parse_error)?;
        match value.get("version").and_then(serde_json::Value::as_u64) {
            Some(1) => serde_json::from_value::<WeightsFileV1>(value).map(Into::into).map_err(parse_error),
            _ => serde_json::from_value(value).map_err(parse_error),
        }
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
