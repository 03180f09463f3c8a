image: comments.pgm
resolution: 0.1ÿ
