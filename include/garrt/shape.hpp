#pragma once
// garrt::shape — collision primitives and triangle meshes.
#include "garrt/shape/shape.hpp"
