# Translator node settings (ROS 2 params file):
#   translator_node --ros-args --params-file config/translator.yaml
# Node fields: nl2ltl_ros.ros.translator_node.TranslatorNodeConfig;
# model fields: nl2ltl_ros.translation.TranslatorConfig (same names, same defaults).
/**:  # every translator_node, in any namespace (ROS 2 params-file wildcard)
  ros__parameters:
    # Folder of a trained model; "" = the embedded drone model that `nl2ltl-ros demo`
    # trains into the user cache dir (~/.cache/nl2ltl_ros/models/drone-embedded).
    model_dir: ""
    domain: drone
    max_command_chars: 2000   # longer commands are answered with status error
    queue_size: 2000          # commands waiting for the model; more are refused with an error
    max_batch: 16             # commands that queued up are translated together, this many at a time (1 = one by one)
    decoding: trie            # trie | grammar | none
    beam_size: 5
    top_k: 5
    confidence_threshold: 0.5 # below it: status clarify (the robot should ask)
    target_error_rate: 0.0    # > 0: set the threshold from the model's calibration at this error rate
    calibrated: true          # temper confidences by the model's fitted temperature
    max_input_chars: 2000
    max_source_tokens: 64
    length_penalty: 0.0
    num_threads: 1            # torch threads (0 = torch's default); 1 is fastest on a busy 2-core CPU
    lean_decoding: true       # embedded model: own forward pass and search, not generate (same answers)
    precision: auto           # auto: bfloat16 on AMX/AVX512-BF16 CPUs, else int8 (near ties rechecked in float32) | float32 | bfloat16 | float16 | int8
