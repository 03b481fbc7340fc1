/* Temporary: the scene module moved to scene/scene.h; this keeps the old include working. */
#include "scene/scene.h"
