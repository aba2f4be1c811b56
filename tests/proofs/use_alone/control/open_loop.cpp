#include <nlhinf/control/open_loop.hpp>

template class nlhinf::OpenLoopMode<double>;
template struct nlhinf::ModeProperties<nlhinf::OpenLoopMode<double>>;
