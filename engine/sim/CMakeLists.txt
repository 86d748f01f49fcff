# The rigid-flexible coupling bearing simulator (DESIGN §1.1, paper §2–4).
add_library(bdx_sim hertz.cc ring_fe.cc load_distribution.cc axial_preload.cc decimator.cc
                    bearing_structure.cc
                    bearing_model.cc simulation_state.cc defect_geometry.cc
                    simulate.cc calibration.cc background.cc transfer_path.cc calibration_json.cc
                    two_stage_minimise.cc)
target_link_libraries(bdx_sim PUBLIC bdx_core bdx_dsp Eigen3::Eigen
                      PRIVATE NLopt::nlopt protobuf::libprotobuf)

bdx_add_test(sim_hertz_test SOURCES hertz_test.cc LIBS bdx_sim LABELS physics)
bdx_add_test(sim_ring_fe_test SOURCES ring_fe_test.cc LIBS bdx_sim LABELS physics)
bdx_add_test(sim_load_distribution_test SOURCES load_distribution_test.cc LIBS bdx_sim
             LABELS physics)
bdx_add_test(sim_axial_preload_test SOURCES axial_preload_test.cc LIBS bdx_sim LABELS physics)
bdx_add_test(sim_decimator_test SOURCES decimator_test.cc LIBS bdx_sim LABELS unit)
bdx_add_test(sim_bisect_test SOURCES bisect_test.cc LABELS unit)
bdx_add_test(sim_bearing_model_test SOURCES bearing_model_test.cc
             LIBS bdx_sim PkgConfig::FFTW3 LABELS physics)
bdx_add_test(sim_bearing_structure_test SOURCES bearing_structure_test.cc LIBS bdx_sim LABELS physics)
bdx_add_test(sim_step_convergence_test SOURCES step_convergence_test.cc
             LIBS bdx_sim PkgConfig::FFTW3 LABELS physics)
bdx_add_test(sim_defect_geometry_test SOURCES defect_geometry_test.cc LIBS bdx_sim LABELS physics)
bdx_add_test(sim_background_test SOURCES background_test.cc LIBS bdx_sim LABELS physics)
bdx_add_test(sim_transfer_path_test SOURCES transfer_path_test.cc LIBS bdx_sim LABELS physics)
bdx_add_test(sim_calibration_test SOURCES calibration_test.cc LIBS bdx_sim LABELS physics)

bdx_add_test(sim_calibration_json_test SOURCES calibration_json_test.cc LIBS bdx_sim LABELS unit)

# The contact loops run across the balls in vector lanes. libm's errno for √ of a negative
# argument (never reached: the approach is clamped at 0) and the floating-point trap flags
# (nothing here reads them) would keep them scalar; neither changes a computed value.
set_source_files_properties(simulation_state.cc PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
