# libFuzzer harnesses (preset `fuzz`: clang-16, AddressSanitizer + UndefinedBehaviorSanitizer).
# One small file per parser that takes outside bytes; fuzz_<name> is built from <name>.cpp,
# its seed corpus is corpus/<name>/ and its dictionary, where one helps, dict/<name>.dict.
# `tools/arcsym fuzz` builds the target arcsym_fuzz and runs them.
add_custom_target(arcsym_fuzz)

function(arcsym_fuzzer name)
  add_executable(fuzz_${name} ${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} arcsym_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(arcsym_fuzz fuzz_${name})
endfunction()

# The intake protocol and its state machine (firmware/src/protocol*.cpp, intake_server*.cpp).
arcsym_fuzzer(protocol_frame arcsym_firmware_intake)
arcsym_fuzzer(protocol_messages arcsym_firmware_intake)
arcsym_fuzzer(intake_session arcsym_firmware_intake)
arcsym_fuzzer(intake_keyed_session arcsym_firmware_intake)
arcsym_fuzzer(path_validator arcsym_firmware_intake)

# Path files: weldpath's loader files and the interpolation they use only (not the whole of weldpath_lib).
set(weldpath_src ${PROJECT_SOURCE_DIR}/tools/weldpath/src)
add_library(fuzz_path_files STATIC ${weldpath_src}/csv_path.cpp ${weldpath_src}/aptcl_path.cpp
                                   ${weldpath_src}/path_files.cpp ${weldpath_src}/path_interpolation.cpp)
target_include_directories(fuzz_path_files PUBLIC ${weldpath_src})
target_link_libraries(fuzz_path_files PUBLIC arcsym_kinematics PRIVATE arcsym_warnings)
arcsym_fuzzer(csv_path fuzz_path_files arcsym_firmware_intake)
arcsym_fuzzer(aptcl_path fuzz_path_files arcsym_firmware_intake)

# Weld program files (tools/weldpath/src/program_file.cpp): read with the cell's TOML reader and
# toml++ mode (arcsym_toml), as weldpath builds it; the seams' geometry as the reader builds it.
add_library(fuzz_program_files STATIC ${weldpath_src}/program_file.cpp ${weldpath_src}/seam_geometry.cpp)
target_link_libraries(fuzz_program_files PUBLIC fuzz_path_files PRIVATE arcsym_cell_file arcsym_toml
                      arcsym_warnings)
arcsym_fuzzer(program_file fuzz_program_files)

# Start-up files: weldctl.toml, the cell file, the URDF loader; relative names in them are read
# from the shipped cells' directory.
arcsym_fuzzer(weldctl_toml arcsym_firmware_config arcsym_urdf)
arcsym_fuzzer(cell_file arcsym_firmware_config arcsym_urdf)
arcsym_fuzzer(urdf arcsym_urdf)
foreach(h weldctl_toml cell_file)
  target_compile_definitions(fuzz_${h} PRIVATE ARCSYM_CELLS_DIR="${PROJECT_SOURCE_DIR}/firmware/cells")
endforeach()

# The CANopen master against the emulated drives on a bus it cannot trust.
arcsym_fuzzer(canopen_master puma_drives_core)

# fwupdate: manifest, bundle, boot record, install protocol, the booted system's slot check.
arcsym_fuzzer(fw_manifest arcsym_fwcore)
arcsym_fuzzer(fw_boot_record arcsym_fwcore)
arcsym_fuzzer(fw_install_protocol arcsym_fwcore)
arcsym_fuzzer(fw_bundle arcsym_fwupdate)
arcsym_fuzzer(fw_slot_check arcsym_fwcore)
