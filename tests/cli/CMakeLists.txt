# The command line end to end (exit codes, messages, files), through tests/cli/cli_test.sh.
foreach(case render_png render_png16_and_exr_layers bad_scene_keeps_existing_output
        syntax_error_has_line_and_column unwritable_output_is_an_error unwritable_output_is_refused_before_the_render
        outputs_never_replace_their_inputs outputs_through_links_and_read_only_outputs interrupted_write_leaves_no_partial_file
        interrupted_validate_leaves_no_povray_running
        full_disk_keeps_existing_output
        export_pov_writes_sdl_command_and_report export_and_import_say_why_an_output_cannot_be_written
        batch_renders_every_scene_at_every_size
        batch_output_pattern_errors batch_reports_bad_scene_and_renders_the_rest batch_write_failure_is_reported_and_the_rest_written
        batch_never_overwrites_its_own_image
        missing_image_library_is_a_clear_error out_of_memory_is_a_clear_error
        inf_pixels_clip_in_integer_outputs_with_a_warning
        size_override_beyond_the_pixel_limit_is_refused scene_over_the_pixel_limit_renders_at_a_smaller_size
        validate_exit_status_pass_fail_error
        validate_retries_povray_startup_timeouts validate_progress_on_a_terminal_only render_progress_bar_on_a_terminal_json_when_asked compare_progress_json
        crop_tiles_merge_into_the_whole_image merge_refuses_gaps_overlaps_and_mismatches crop_and_shard_values_are_checked
        shards_together_render_exactly_the_batch
        explain_text_names_the_object_and_lights explain_json_value_is_the_rendered_pixel explain_errors_exit_1
        explain_command_printed_by_validate_works
        compare_exit_status_0_to_4 compare_writes_its_reports
        validate_refuses_scenes_that_share_a_report_folder validate_threads_are_range_checked
        report_folder_is_checked_before_the_work compare_report_never_replaces_its_inputs
        mesh_formats_render_the_same_pixels import_gltf_then_render
        version_names_revision_and_openimageio git_revision_is_taken_at_build_time misuse_exits_1_with_the_usage_line
        renders_are_byte_for_byte_reproducible exr_compression_option stats_json_has_the_stats_figures
        scene_from_stdin_and_image_to_stdout)
  add_test(NAME cli.${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:phong> ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endforeach()

# Warnings for likely mistakes (lint/scene_warnings.h), through tests/cli/warnings_test.sh.
foreach(case render_warns_and_still_succeeds no_warnings_silences_them compare_and_validate_warn)
  add_test(NAME cli.warnings.${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/warnings_test.sh $<TARGET_FILE:phong> ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(cli.warnings.${case} PROPERTIES LABELS cli)
endforeach()
