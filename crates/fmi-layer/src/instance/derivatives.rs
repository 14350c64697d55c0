//! Products of the Jacobian: directional and adjoint derivatives.

use crate::capabilities::{ADJOINT_DERIVATIVES, DIRECTIONAL_DERIVATIVES};
use crate::dialect::{Call, Values};
use crate::log::Log;
use crate::model::{Causality, DerivativeRequest, Model, is_state};

use super::core::{CallResult, Core, Product};
use super::lookup::Requested;

impl<M: Model> Core<M> {
    /// A product of the Jacobian (`product`) for the declared unknowns (state derivatives, Real
    /// outputs) and knowns (continuous states, Real inputs); `seed` and `out` have the lengths the
    /// product needs (the boundary checks them).
    pub fn partial_derivatives(
        &self,
        log: &Log,
        product: Product,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> CallResult {
        self.require(log, Call::DirectionalDerivative)?;
        if !M::provides_directional_derivative() {
            let capability = match product {
                Product::Directional => DIRECTIONAL_DERIVATIVES,
                Product::Adjoint => ADJOINT_DERIVATIVES,
            };
            return Err(log.error(&format!("not supported: {}", capability.refusal(self.dialect))));
        }
        match product {
            Product::Directional => self.directional(log, unknowns, knowns, seed, out),
            Product::Adjoint => self.adjoint(log, unknowns, knowns, seed, out),
        }
    }

    /// `out = J seed`; an unknown or known of another kind is refused by name.
    pub(super) fn directional(
        &self,
        log: &Log,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> CallResult {
        for &vr in unknowns {
            let (_, v) = self.table.lookup_as(log, vr, Requested::Values(Values::Real), self.dialect)?;
            if v.derivative_of.is_none() && v.causality != Causality::Output {
                return Err(log.error(&format!(
                    "'{}' (value reference {vr}) is not an unknown: give state derivatives or outputs",
                    v.name
                )));
            }
        }
        for &vr in knowns {
            let (_, v) = self.table.lookup_as(log, vr, Requested::Values(Values::Real), self.dialect)?;
            if !is_state(&self.table.vars, &v.name) && v.causality != Causality::Input {
                return Err(log.error(&format!(
                    "'{}' (value reference {vr}) is not a known: give continuous states or inputs",
                    v.name
                )));
            }
        }
        if let Some(i) = seed.iter().position(|v| !v.is_finite()) {
            return Err(log.error(&format!("dvKnown[{i}] = {} is not finite", seed[i])));
        }
        let mut result = vec![0.0; out.len()];
        let request = DerivativeRequest { unknowns, knowns, seed };
        self.model.directional_derivative(request, &mut result).map_err(|m| log.error(&m))?;
        if let Some(i) = result.iter().position(|v| !v.is_finite()) {
            return Err(log.error(&format!("the directional derivative of unknown {i} is not finite here")));
        }
        out.copy_from_slice(&result);
        Ok(())
    }

    /// `out = seed^T J` (the adjoint derivative, FMI 3.0), one directional derivative per known:
    /// the models of this layer give J column by column, and their knowns are few.
    pub(super) fn adjoint(
        &self,
        log: &Log,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> CallResult {
        if let Some(i) = seed.iter().position(|v| !v.is_finite()) {
            return Err(log.error(&format!("seed[{i}] = {} is not finite", seed[i])));
        }
        let mut column = vec![0.0; unknowns.len()];
        let mut result = vec![0.0; knowns.len()];
        for (r, known) in result.iter_mut().zip(knowns) {
            self.directional(log, unknowns, std::slice::from_ref(known), &[1.0], &mut column)?;
            *r = column.iter().zip(seed).map(|(j, s)| j * s).sum();
        }
        out.copy_from_slice(&result);
        Ok(())
    }
}
