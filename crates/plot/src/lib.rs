//! cspace-plot: in progress.
