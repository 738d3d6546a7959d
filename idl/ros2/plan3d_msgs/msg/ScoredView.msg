float32 discount
uint8[] voxels
uint8[] coarse
