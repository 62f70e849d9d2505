# cad_out — DXF (wire EDM), SVG drawings, meshes through assimp, the shift drum (DXF R2000, STEP via OpenCASCADE)
add_library(cad_out OBJECT arcfit.c dxf.c svg.c mesh.c tmpfile.c fe_files.c)
target_include_directories(cad_out PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cad_out PUBLIC geartooth fea PkgConfig::ASSIMP ${MATH_LIB})

# The shift drum's and the bodies' STEP solids: drum_occt.cpp and body_occt.cpp are the C++
# files (OpenCASCADE behind extern "C").
# DataExchange's targets name the Visualization and ApplicationFramework ones, so those are found too.
find_package(OpenCASCADE REQUIRED COMPONENTS FoundationClasses ModelingData ModelingAlgorithms
             Visualization ApplicationFramework DataExchange)
target_sources(cad_out PRIVATE drum_occt.cpp body_occt.cpp dxf2000.c)
target_include_directories(cad_out SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(cad_out PUBLIC shiftdrum TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo
                      TKTopAlgo TKPrim TKBO TKBool TKOffset TKMesh TKShHealing TKXSBase TKSTEP)
