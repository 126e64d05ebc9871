//! Tests of the flight mechanics against things it did not produce.

mod cyclic_response;
mod derivative_convergence;
mod evaluation;
mod modes;
mod properties;
