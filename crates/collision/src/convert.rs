//! Conversions between nalgebra (our API) and glam (parry's). (Being implemented.)
