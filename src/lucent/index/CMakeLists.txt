# Spatial index and the PCA normals built on it (paper Step 1).
add_library(lucent_index STATIC KthDistanceNearQueries.cpp NeighbourGrid.cpp NormalEstimation.cpp SymmetricEigen.cpp)
add_library(lucent::index ALIAS lucent_index)
lucent_module(lucent_index index)
target_link_libraries(lucent_index PUBLIC lucent::core PRIVATE OpenMP::OpenMP_CXX fmt::fmt lucent_warnings lucent_opt)
