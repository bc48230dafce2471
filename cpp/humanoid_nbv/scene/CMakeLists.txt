hnbv_add_stage(scene SOURCES mesh.cpp scene.cpp builtin_scenes.cpp DEPS hnbv::core)
