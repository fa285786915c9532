// Host unit tests of the portable firmware core (doctest), built under ASan/UBSan.
#include <climits>
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
