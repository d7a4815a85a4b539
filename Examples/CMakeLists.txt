# A separate CMake project that uses an installed ZooVolume, as a user's project would:
#   cmake -S Examples -B build-examples -DCMAKE_PREFIX_PATH=<ZooVolume install prefix>
cmake_minimum_required(VERSION 3.16)
project(ZooVolumeExamples LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(Python3 COMPONENTS Interpreter Development)
find_package(ZooVolume REQUIRED)
find_package(VTK REQUIRED COMPONENTS FiltersSources RenderingVolume RenderingVolumeOpenGL2
  RenderingOpenGL2 IOImage)

add_executable(HeadlessVolume Cxx/HeadlessVolume.cxx)
target_link_libraries(HeadlessVolume PRIVATE ZooVolume::Rendering ZooVolume::Filters
  VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::IOImage)
zoovolume_link_osmesa_first(HeadlessVolume)
vtk_module_autoinit(TARGETS HeadlessVolume MODULES VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2)

add_executable(ProjectedCells Cxx/ProjectedCells.cxx)
target_link_libraries(ProjectedCells PRIVATE ZooVolume::Rendering ZooVolume::Filters
  VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::IOImage)
zoovolume_link_osmesa_first(ProjectedCells)
vtk_module_autoinit(TARGETS ProjectedCells MODULES VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2)
