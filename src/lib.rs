//! rotorsim: a real-time nonlinear UH-60A flight simulator for research.
