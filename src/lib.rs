//! facade
pub use cgar_math as math;
