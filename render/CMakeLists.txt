# Drawing off-screen (docs/figures.md, "How it is drawn"): the OSMesa context VTK
# draws into, the paper's figures drawn from a run's result files, frame sequences, image hashes.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonColor ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle
  FiltersCore FiltersSources FiltersGeneral FiltersGeometry IOImage IOXML IOInfovis IOMovie IOOggTheora)

find_package(nlohmann_json 3 REQUIRED)

add_library(fracviz_render STATIC OffscreenContext.cpp ResultTable.cpp ChartPage.cpp PairTrace.cpp
  TwoBodyFigures.cpp ColumnFigure.cpp VelocityFigure.cpp TimelineFigure.cpp CollisionIntervals.cpp RunPlots.cpp Figures.cpp)
target_include_directories(fracviz_render PUBLIC ${PROJECT_SOURCE_DIR})
# OSMesa first: its GL symbols must win over libGL's that VTK links (see OffscreenContext.cpp).
target_link_libraries(fracviz_render
  PUBLIC PkgConfig::OSMesa ${CMAKE_DL_LIBS} nlohmann_json::nlohmann_json
         VTK::CommonCore VTK::CommonDataModel VTK::CommonColor VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContext2D
         VTK::RenderingContextOpenGL2 VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType
         VTK::RenderingAnnotation VTK::InteractionStyle VTK::FiltersCore VTK::FiltersSources
         VTK::FiltersGeneral VTK::FiltersGeometry VTK::IOImage VTK::IOXML VTK::IOInfovis
         VTK::IOMovie VTK::IOOggTheora
  PRIVATE fracviz_results fracviz_options)
# VTK's GLEW must find our glXGetProcAddressARB and glewInit in the executable's dynamic symbols.
target_link_options(fracviz_render INTERFACE "LINKER:--export-dynamic-symbol=glXGetProcAddressARB"
                                             "LINKER:--export-dynamic-symbol=glewInit")
target_compile_features(fracviz_render PUBLIC cxx_std_20)
if(FRACVIZ_SANITIZE)
  target_compile_definitions(fracviz_render PRIVATE FRACVIZ_LEAK_CHECKED)  # OffscreenContext.cpp
endif()

# Figures and pictures (each file one figure or one tool; docs/figures.md).
target_sources(fracviz_render PRIVATE ImageHash.cpp)
target_sources(fracviz_render PRIVATE TrajectoryFigure.cpp FrameScene.cpp FrameSequence.cpp FrameMovie.cpp)
