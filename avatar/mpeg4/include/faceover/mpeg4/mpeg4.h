// faceover/mpeg4/mpeg4.h — umbrella header for faceover::mpeg4: the MPEG-4 Face
// Animation tables (fdp.h: the 84 feature points; fap.h: the 68 animation
// parameters; fapu.h: units measured on a neutral face). docs/mpeg4.md is the long form.
#pragma once

#include "faceover/mpeg4/fap.h"
#include "faceover/mpeg4/fapu.h"
#include "faceover/mpeg4/fdp.h"
