// No-heap proof, float: the same cases as no_heap_double.test.cpp, instantiated for float.
#define NLHINF_PROOF_SCALAR float
#include "no_heap_control.cases.hpp"
#include "no_heap_core.cases.hpp"
#include "no_heap_sampled.cases.hpp"
