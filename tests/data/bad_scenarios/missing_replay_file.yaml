# expect: missing_replay_file.yaml:3:34: key 'trajectory.file': no such file
duration: 5
trajectory: {type: replay, file: does_not_exist.csv}
