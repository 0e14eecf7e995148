# The randomised fault campaign: the real controller, supervisor and cycle exchange against the
# simulated drives, many seeds, invariants after every cycle. `tools/arcsym faults --seeds N`
# runs it at length; CI runs 100 seeds.
add_executable(arcsym_fault_campaign fault_campaign.cpp fault_campaign_main.cpp)
target_link_libraries(arcsym_fault_campaign PRIVATE arcsym_firmware_cycle arcsym_warnings)
add_test(NAME faults.campaign COMMAND arcsym_fault_campaign --seeds 100 --first 1)
set_tests_properties(faults.campaign PROPERTIES LABELS unit TIMEOUT 120)
