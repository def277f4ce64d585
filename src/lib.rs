//! cspace facade.
