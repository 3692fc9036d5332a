# What a report's figure adds to a render: the map scale of an orthographic view (1:N at
# D dpi, the CRS's unit), the world file of a plan, named views square to the walls, and
# the scale bar and north arrow drawn over the image (Cairo).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(lucent_figures STATIC LinearUnit.cpp MapScale.cpp NamedViews.cpp ScaleBar.cpp)
add_library(lucent::figures ALIAS lucent_figures)
lucent_module(lucent_figures figures)
target_link_libraries(lucent_figures PUBLIC lucent::core lucent::camera lucent::analysis
                      PRIVATE PkgConfig::CAIRO fmt::fmt lucent_warnings lucent_opt)
