add_executable(kiwi_cli
  kiwi.c
  options.c
  usage.c
  output.c
  cmd_analyze.c
  cmd_body_law.c
  cmd_c2d.c
  cmd_design.c
  cmd_feedback.c
  cmd_fit.c
  fit_groups.c
  pose_errors.c
  cmd_crossval.c
  cmd_timing.c
  cmd_validate.c
  compare.c
  crossval_print.c
  cmd_ident.c
  cmd_sweep.c
  sweep_file.c
  sweep_rows.c
  clock.c
  cmd_slip.c
  slip_rows.c
  run_args.c
  run_despike.c
  cmd_loop.c
  loop_run.c
  cmd_robust.c
  control_args.c
  cmd_d2c.c
  cmd_frequency.c
  frequency_grid.c
  cmd_live.c
  cmd_model.c
  cmd_export.c
  cmd_codegen.c
  cmd_report.c
  report_html.c
  report_sections.c
  report_analysis.c
  report_validation.c
  report_law.c
  codegen_write.c
  cmd_params.c
  params_write.c
  cmd_plot.c
  cmd_response.c
  response_grid.c
  cmd_sim.c
  simulate_table.c
  cmd_transfer.c
  input_table.c
  number.c
  plot_control.c
  plot_validate.c
  plot_slip.c
  plot_layout.c
  plot_sweep.c
  plot_gnuplot.c
  print_system.c
  quote.c
  read_line.c
  # the library's base (its strict decimal reader, regular-file opening,
  # quoting), whose symbols are private to the shared library
  $<TARGET_OBJECTS:kiwi_base>)
target_include_directories(kiwi_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(kiwi_cli PROPERTIES
  OUTPUT_NAME kiwi
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(kiwi_cli PRIVATE kiwi kiwi_warnings Threads::Threads ${KIWI_LIBM})
if(KIWI_MPI)
  # kiwi sweep over MPI ranks; the library itself stays free of MPI
  find_package(MPI REQUIRED COMPONENTS C)
  target_sources(kiwi_cli PRIVATE sweep_mpi.c)
  target_compile_definitions(kiwi_cli PRIVATE KIWI_MPI=1)
  target_link_libraries(kiwi_cli PRIVATE MPI::MPI_C)
endif()
install(TARGETS kiwi_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
