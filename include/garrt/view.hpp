#pragma once
/// @file
/// garrt::view — the data of the 3-D HTML viewer (garrt-view, garrt-scene --html) and the page.

#include "garrt/view/html.hpp"
#include "garrt/view/view_data.hpp"
