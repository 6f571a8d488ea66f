duration: 5
trajectory: {type: replay, file: does_not_exist.csv}
