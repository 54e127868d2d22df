#pragma once
// Signal analysis of one case's time histories, one header per concept:
//   signal.hpp     uniformly sampled signals, fit statuses, resampling;
//   spectrum.hpp   the significant bandwidth of a record (Welch periodogram);
//   modal_fit.hpp  damped sinusoids (matrix pencil): frequency and damping of the modes;
//   tail_fit.hpp   steady values (inverse-power tail fit, final value, tail mean, peak).

#include "wakesweep/study/modal_fit.hpp"
#include "wakesweep/study/signal.hpp"
#include "wakesweep/study/spectrum.hpp"
#include "wakesweep/study/tail_fit.hpp"
