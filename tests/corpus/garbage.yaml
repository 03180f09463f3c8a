image: [[[
  : : }
	- garbage
