// (interface only; implementations live beside it)
#include "perception/perception.h"
