// The planner kernel of Tani (1996), sections 4.2-4.3 and 5.2-5.3: everything at once.
#pragma once

#include "situated/plan/baselines.hpp"
#include "situated/plan/config.hpp"
#include "situated/plan/cost.hpp"
#include "situated/plan/d2_study.hpp"
#include "situated/plan/search.hpp"
#include "situated/plan/types.hpp"
