# arcsym_urdf: the robot chain of a URDF file, read with urdfdom, for the cell reader of the host
# programs. urdfdom ships only shared libraries, so the static target programs never link this.
find_package(urdfdom REQUIRED)

add_library(arcsym_urdf STATIC src/urdf_chain.cpp src/urdfdom_parse.cpp)
target_include_directories(arcsym_urdf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(arcsym_urdf SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(arcsym_urdf PUBLIC arcsym_cell PRIVATE ${urdfdom_LIBRARIES} arcsym_warnings)
