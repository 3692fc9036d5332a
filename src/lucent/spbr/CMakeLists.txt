# The SPBR model, whatever draws it: subset layout (SplatBuffer), opacity control (Eq. 1),
# frame settings and splat constants, the splat-side and resolve rules, picking.
add_library(lucent_spbr STATIC SplatBuffer.cpp OpacityControl.cpp EdgeHighlight.cpp FrameSettings.cpp SubsetSums.cpp Picking.cpp)
add_library(lucent::spbr ALIAS lucent_spbr)
lucent_module(lucent_spbr spbr)
target_link_libraries(lucent_spbr PUBLIC lucent::core lucent::camera lucent::shading lucent::index
                      PRIVATE OpenMP::OpenMP_CXX fmt::fmt lucent_warnings lucent_opt)
